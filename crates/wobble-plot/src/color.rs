//! Colours, the Okabe–Ito palette and colour maps.

/// An sRGB colour with opacity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Color {
    /// Red, 0–255.
    pub r: u8,
    /// Green, 0–255.
    pub g: u8,
    /// Blue, 0–255.
    pub b: u8,
    /// Opacity, 0 (transparent) to 1 (opaque).
    pub a: f64,
}

impl Color {
    /// An opaque colour from its red, green and blue bytes.
    pub const fn rgb(r: u8, g: u8, b: u8) -> Self {
        Self { r, g, b, a: 1.0 }
    }

    /// An opaque colour from a `0xRRGGBB` literal.
    pub const fn hex(v: u32) -> Self {
        Self::rgb((v >> 16) as u8, (v >> 8) as u8, v as u8)
    }

    /// The same colour with opacity `a` (clamped to 0–1).
    pub fn with_alpha(self, a: f64) -> Self {
        Self {
            a: if a.is_finite() {
                a.clamp(0.0, 1.0)
            } else {
                1.0
            },
            ..self
        }
    }

    /// Linear interpolation between `self` (t = 0) and `other` (t = 1).
    pub fn lerp(self, other: Color, t: f64) -> Color {
        let t = if t.is_finite() {
            t.clamp(0.0, 1.0)
        } else {
            0.0
        };
        let m = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * t).round() as u8;
        Color {
            r: m(self.r, other.r),
            g: m(self.g, other.g),
            b: m(self.b, other.b),
            a: self.a + (other.a - self.a) * t,
        }
    }

    /// Black.
    pub const BLACK: Color = Color::rgb(0, 0, 0);
    /// White.
    pub const WHITE: Color = Color::rgb(255, 255, 255);
    /// Neutral grey used for stable domains in stability charts (thesis style).
    pub const STABLE_GREY: Color = Color::rgb(0xbe, 0xbe, 0xbe);
    /// Light grey for grid lines.
    pub const GRID_GREY: Color = Color::rgb(0xe3, 0xe3, 0xe3);
    /// Mid grey.
    pub const GREY: Color = Color::rgb(0x80, 0x80, 0x80);
    /// Okabe–Ito orange.
    pub const ORANGE: Color = Color::hex(0xE69F00);
    /// Okabe–Ito sky blue.
    pub const SKY_BLUE: Color = Color::hex(0x56B4E9);
    /// Okabe–Ito bluish green.
    pub const GREEN: Color = Color::hex(0x009E73);
    /// Okabe–Ito yellow (weak on white: use for fills, not thin lines).
    pub const YELLOW: Color = Color::hex(0xF0E442);
    /// Okabe–Ito blue.
    pub const BLUE: Color = Color::hex(0x0072B2);
    /// Okabe–Ito vermillion (the palette's red).
    pub const VERMILLION: Color = Color::hex(0xD55E00);
    /// Okabe–Ito reddish purple.
    pub const PURPLE: Color = Color::hex(0xCC79A7);
}

/// The colour-blind-safe Okabe–Ito palette, ordered for lines on white
/// (strong colours first, yellow last).
pub const PALETTE: [Color; 8] = [
    Color::BLUE,
    Color::VERMILLION,
    Color::GREEN,
    Color::ORANGE,
    Color::PURPLE,
    Color::SKY_BLUE,
    Color::BLACK,
    Color::YELLOW,
];

/// The `i`-th palette colour (cycling).
pub fn palette(i: usize) -> Color {
    PALETTE[i % PALETTE.len()]
}

/// A map from a scalar to a colour, used by heatmaps and colour bars.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Colormap {
    /// Blue – white – red, white at `center`; limits symmetric about the centre
    /// (so the sign of e.g. a spectral abscissa reads at a glance).
    Diverging {
        /// The value drawn white (usually 0).
        center: f64,
    },
    /// Perceptually ordered dark-blue → green → yellow (viridis-like).
    Viridis,
    /// White → black.
    Greys,
}

const DIVERGING: [(f64, Color); 5] = [
    (0.0, Color::hex(0x2166AC)),
    (0.25, Color::hex(0x92C5DE)),
    (0.5, Color::hex(0xF7F7F7)),
    (0.75, Color::hex(0xF4A582)),
    (1.0, Color::hex(0xB2182B)),
];

const VIRIDIS: [(f64, Color); 6] = [
    (0.0, Color::hex(0x440154)),
    (0.2, Color::hex(0x414487)),
    (0.4, Color::hex(0x2A788E)),
    (0.6, Color::hex(0x22A884)),
    (0.8, Color::hex(0x7AD151)),
    (1.0, Color::hex(0xFDE725)),
];

const GREYS: [(f64, Color); 2] = [(0.0, Color::WHITE), (1.0, Color::hex(0x202020))];

fn ramp(stops: &[(f64, Color)], t: f64) -> Color {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.5
    };
    for w in stops.windows(2) {
        let (t0, c0) = w[0];
        let (t1, c1) = w[1];
        if t <= t1 {
            return c0.lerp(c1, (t - t0) / (t1 - t0));
        }
    }
    stops[stops.len() - 1].1
}

impl Colormap {
    /// Colour for the normalised position `t` in 0–1.
    pub fn at(&self, t: f64) -> Color {
        match self {
            Colormap::Diverging { .. } => ramp(&DIVERGING, t),
            Colormap::Viridis => ramp(&VIRIDIS, t),
            Colormap::Greys => ramp(&GREYS, t),
        }
    }

    /// The colour limits for data spanning `[lo, hi]` (symmetric about the
    /// centre for a diverging map; padded when degenerate).
    pub fn limits(&self, lo: f64, hi: f64) -> (f64, f64) {
        match self {
            Colormap::Diverging { center } => {
                let c = if center.is_finite() { *center } else { 0.0 };
                let m = (hi - c).abs().max((lo - c).abs());
                let m = if m > 0.0 && m.is_finite() { m } else { 1.0 };
                (c - m, c + m)
            }
            _ => {
                if hi > lo {
                    (lo, hi)
                } else {
                    crate::ticks::pad_degenerate(lo, hi)
                }
            }
        }
    }
}
