//! Progress of a long run: an indicatif bar (steps, SPS, ETA, last return) on a terminal,
//! plain log lines on stderr otherwise.
use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Reports training progress.
pub struct Progress {
    bar: Option<ProgressBar>,
    total: u64,
    next_line: u64,
}

impl Progress {
    /// A reporter for `total` steps, `done` of them already taken (resume).
    pub fn new(total: u64, done: u64) -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
            let style = ProgressStyle::with_template(
                "{bar:30} {human_pos}/{human_len} steps  {msg}  ETA {eta}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar());
            bar.set_style(style);
            bar.set_position(done);
            bar
        });
        Self {
            bar,
            total,
            next_line: done + total / 10,
        }
    }

    /// Steps taken so far, throughput and the mean return of recent episodes.
    pub fn set(&mut self, step: u64, sps: f64, last_return: Option<f64>) {
        let ret = last_return.map_or("–".into(), |r| format!("{r:.1}"));
        match &self.bar {
            Some(bar) => {
                bar.set_position(step);
                bar.set_message(format!("{sps:.0} SPS  return {ret}"));
            }
            None if step >= self.next_line => {
                eprintln!("step {step}/{}  {sps:.0} SPS  return {ret}", self.total);
                self.next_line = step + self.total / 10;
            }
            None => {}
        }
    }

    /// A line above the bar (evaluations, checkpoints).
    pub fn note(&self, line: &str) {
        match &self.bar {
            Some(bar) => bar.println(line),
            None => eprintln!("{line}"),
        }
    }

    /// Clears the bar.
    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}
