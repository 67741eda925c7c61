//! The one embedded font: its bytes, its family name (for plotters and the SVG output) and
//! its parsed form. The canvas and the text layout both use it; neither imports the other.

use ab_glyph::FontRef;
use std::sync::OnceLock;

/// DejaVu Sans (Bitstream Vera licence, see `fonts/LICENSE-DejaVu.txt`).
pub(crate) static FONT_BYTES: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");
/// Family name used for registration with plotters and in SVG output.
pub(crate) const FONT_FAMILY: &str = "DejaVu Sans";

/// The embedded font, parsed once. Also registers it with plotters.
pub(crate) fn font() -> &'static FontRef<'static> {
    static FONT: OnceLock<FontRef<'static>> = OnceLock::new();
    FONT.get_or_init(|| {
        let _ = plotters::style::register_font(
            FONT_FAMILY,
            plotters::style::FontStyle::Normal,
            FONT_BYTES,
        );
        // The bytes are compiled in and checked by the tests: parsing cannot fail.
        FontRef::try_from_slice(FONT_BYTES).expect("embedded DejaVu Sans parses")
    })
}
