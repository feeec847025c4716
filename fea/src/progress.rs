//! A progress line for long solves on stderr: phase, iteration, relative residual, a bar (the residual's
//! progress towards the tolerance on a log scale) and the elapsed time. Redrawn at most five times a second;
//! on a terminal the line is rewritten in place (carriage return), otherwise one line per update is printed
//! every two seconds so that logs stay short.
use std::io::{IsTerminal, Write};
use std::time::Instant;

/// Progress reporter; `enabled = false` prints nothing.
pub struct Progress {
    enabled: bool,
    tty: bool,
    start: Instant,
    last: Option<Instant>,
    drawn: bool,
}

impl Progress {
    pub fn new(enabled: bool) -> Self {
        Progress {
            enabled,
            tty: std::io::stderr().is_terminal(),
            start: Instant::now(),
            last: None,
            drawn: false,
        }
    }

    /// Seconds since the reporter was created.
    pub fn elapsed(&self) -> f64 {
        self.start.elapsed().as_secs_f64()
    }

    /// The text of one progress line (without the carriage return).
    pub fn line(phase: &str, iteration: usize, residual: f64, tol: f64, elapsed: f64) -> String {
        const W: usize = 24;
        let frac = if residual <= tol {
            1.0
        } else if residual >= 1.0 || !(tol > 0.0) {
            0.0
        } else {
            residual.ln() / tol.ln()
        };
        let full = ((frac * W as f64).round() as usize).min(W);
        format!(
            "fea: {phase} [{}{}] iteration {iteration}, residual {residual:.2e} (tol {tol:.0e}), {elapsed:.1} s",
            "#".repeat(full),
            "-".repeat(W - full)
        )
    }

    /// Reports an iteration; throttled.
    pub fn update(&mut self, phase: &str, iteration: usize, residual: f64, tol: f64) {
        if !self.enabled {
            return;
        }
        let every = if self.tty { 0.2 } else { 2.0 };
        if self.last.is_some_and(|t| t.elapsed().as_secs_f64() < every) {
            return;
        }
        self.last = Some(Instant::now());
        let l = Self::line(phase, iteration, residual, tol, self.elapsed());
        let mut e = std::io::stderr().lock();
        if self.tty {
            let _ = write!(e, "\r{l}\x1b[K");
            self.drawn = true;
        } else {
            let _ = writeln!(e, "{l}");
        }
        let _ = e.flush();
    }

    /// Reports a phase without iterations (assembly, factorisation, set-up).
    pub fn phase(&mut self, text: &str) {
        if !self.enabled {
            return;
        }
        let mut e = std::io::stderr().lock();
        if self.tty && self.drawn {
            let _ = writeln!(e);
            self.drawn = false;
        }
        let _ = writeln!(e, "fea: {text} ({:.1} s)", self.elapsed());
    }

    /// Ends an in-place line.
    pub fn finish(&mut self) {
        if self.enabled && self.tty && self.drawn {
            let _ = writeln!(std::io::stderr());
            self.drawn = false;
        }
    }
}
