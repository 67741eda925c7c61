//! Events of a run: the fall |φ| = π/2, the PD skater's singular surface B(φ, σ) = 0 of
//! (3.3.6), and any user event g(t, x) = 0.

use crate::model::{Controlled, ModelKind};
use std::f64::consts::FRAC_PI_2;
use std::sync::Arc;
use wobble_ode::{Direction, Event};

/// |B(φ, σ)| of (3.3.6) below which the PD skater's implicit equation counts as singular.
pub(crate) const SINGULAR_LEVEL: f64 = 1e-6;

/// An event function g(t, x).
pub type EventFn = dyn Fn(f64, &[f64]) -> f64 + Send + Sync;

/// A user event g(t, x) = 0 of a run, located on the dense output (see [`wobble_ode::Event`]).
///
/// ```
/// use wobble::simulate::{Direction, SimEvent};
/// // φ (state index 1 of the controlled models) crossing 0.1 rad upwards ends the run
/// let e = SimEvent::new(|_t, x| x[1] - 0.1).direction(Direction::Rising).terminal();
/// assert!(e.is_terminal());
/// ```
#[derive(Clone)]
pub struct SimEvent {
    g: Arc<EventFn>,
    direction: Direction,
    terminal: bool,
}

impl SimEvent {
    /// A non-terminal event on every sign change of `g(t, x)`.
    pub fn new(g: impl Fn(f64, &[f64]) -> f64 + Send + Sync + 'static) -> Self {
        SimEvent {
            g: Arc::new(g),
            direction: Direction::Both,
            terminal: false,
        }
    }

    /// Only count sign changes in `direction`.
    pub fn direction(mut self, direction: Direction) -> Self {
        self.direction = direction;
        self
    }

    /// Stop the run at this event ([`super::Ending::Event`]).
    pub fn terminal(mut self) -> Self {
        self.terminal = true;
        self
    }

    /// Whether the event stops the run.
    pub fn is_terminal(&self) -> bool {
        self.terminal
    }

    fn to_ode(&self) -> Event<'_> {
        let g = &self.g;
        let e = Event::new(move |t, x: &[f64]| g(t, x)).direction(self.direction);
        if self.terminal {
            e.terminal()
        } else {
            e
        }
    }
}

impl std::fmt::Debug for SimEvent {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SimEvent")
            .field("direction", &self.direction)
            .field("terminal", &self.terminal)
            .finish_non_exhaustive()
    }
}

/// Index of φ in the state of a model.
pub(crate) fn phi_index(kind: ModelKind) -> usize {
    match kind {
        ModelKind::SelfBalancing => 2,
        _ => 1,
    }
}

/// What a located event means for the run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Role {
    Fall,
    Singular,
    User(usize),
}

/// The events passed to the solver, in order: the two fall events (if `fall`), the singular
/// surface of the PD skater (if `pd`), then the user's; and what each index means.
pub(crate) fn solver_events<'a>(
    kind: ModelKind,
    fall: bool,
    pd: Option<(&'a Controlled, f64)>,
    user: &'a [SimEvent],
) -> (Vec<Event<'a>>, Vec<Role>) {
    let iphi = phi_index(kind);
    let mut events = Vec::new();
    let mut roles = Vec::new();
    if fall {
        events.push(
            Event::new(move |_t, x: &[f64]| x[iphi] - FRAC_PI_2)
                .direction(Direction::Rising)
                .terminal(),
        );
        events.push(
            Event::new(move |_t, x: &[f64]| x[iphi] + FRAC_PI_2)
                .direction(Direction::Falling)
                .terminal(),
        );
        roles.extend([Role::Fall, Role::Fall]);
    }
    if let Some((m, sign)) = pd {
        events.push(
            Event::new(move |_t, x: &[f64]| sign * m.pd_b(x[1], x[0]) - SINGULAR_LEVEL)
                .direction(Direction::Falling)
                .terminal(),
        );
        roles.push(Role::Singular);
    }
    for (i, e) in user.iter().enumerate() {
        events.push(e.to_ode());
        roles.push(Role::User(i));
    }
    (events, roles)
}

/// The fall events |φ| = π/2 of a controlled model (φ at index 1), terminal.
pub(crate) fn fall_events() -> [Event<'static>; 2] {
    [
        Event::new(|_t, x: &[f64]| x[1] - FRAC_PI_2)
            .direction(Direction::Rising)
            .terminal(),
        Event::new(|_t, x: &[f64]| x[1] + FRAC_PI_2)
            .direction(Direction::Falling)
            .terminal(),
    ]
}
