//! Standard output that a closed pipe cannot crash: when the reader goes away
//! (`busdyn road | head -1`) the rest of the output is dropped quietly and the command goes on
//! to write the files it was asked for; any other failure (a full device) is an error.

use std::io::{BufWriter, Write};

use busdyn_core::{BusdynError, Result};

/// The command's standard output. `writeln!(out, ...)?` works as on any writer, with busdyn's
/// error type.
pub struct Out {
    w: BufWriter<Box<dyn Write>>,
    closed: bool,
}

impl Out {
    /// The process's standard output.
    pub fn stdout() -> Self {
        Self::new(Box::new(std::io::stdout()))
    }

    /// Output into any writer (tests).
    pub fn new(w: Box<dyn Write>) -> Self {
        Self {
            w: BufWriter::new(w),
            closed: false,
        }
    }

    /// True once the reader has gone away.
    pub fn is_closed(&self) -> bool {
        self.closed
    }

    fn check(&mut self, r: std::io::Result<()>) -> Result<()> {
        match r {
            Ok(()) => Ok(()),
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {
                self.closed = true;
                Ok(())
            }
            Err(e) => Err(BusdynError::Io {
                action: "write".into(),
                file: "standard output".into(),
                message: e.to_string(),
                kind: e.kind(),
            }),
        }
    }

    /// Formatted text (what `write!`/`writeln!` call).
    pub fn write_fmt(&mut self, args: std::fmt::Arguments<'_>) -> Result<()> {
        if self.closed {
            return Ok(());
        }
        let r = self.w.write_fmt(args);
        self.check(r)
    }

    /// Raw bytes (a CSV written to standard output).
    pub fn write_all(&mut self, bytes: &[u8]) -> Result<()> {
        if self.closed {
            return Ok(());
        }
        let r = self.w.write_all(bytes);
        self.check(r)
    }

    /// Send everything buffered (before a message on standard error, and at the end).
    pub fn flush(&mut self) -> Result<()> {
        if self.closed {
            return Ok(());
        }
        let r = self.w.flush();
        self.check(r)
    }
}

/// A progress bar on standard error for `total` items named `unit` (`cases`, `grid points`),
/// only when standard error is a terminal and there are more than `min` items.
pub(crate) fn progress_bar(total: usize, unit: &str, min: usize) -> Option<indicatif::ProgressBar> {
    use std::io::IsTerminal;
    (std::io::stderr().is_terminal() && total > min).then(|| {
        let b = indicatif::ProgressBar::new(total as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template(&format!(
                "{{bar:40}} {{pos}}/{{len}} {unit} {{per_sec}} eta {{eta}}"
            ))
            .expect("valid template"),
        );
        b
    })
}
