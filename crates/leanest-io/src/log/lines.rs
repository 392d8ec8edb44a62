//! Line numbers for error messages.
//!
//! The csv crate reports where it *started* reading a record, which is
//! before any blank lines it skipped, and it counts a CRLF as two line
//! breaks. So the reader passes its input through [`LineTracked`], which
//! notes the byte offset and line number where each line's content starts;
//! a record's line is then the first content start at or after the record's
//! byte offset. Entries behind the csv reader's position are dropped, so
//! memory stays bounded by what the csv buffer holds.

use std::collections::VecDeque;
use std::io::{self, Read};

/// A reader that remembers where lines with content begin.
pub(crate) struct LineTracked<R> {
    inner: R,
    offset: u64,
    line: u64,
    at_line_start: bool,
    starts: VecDeque<(u64, u64)>,
}

impl<R: Read> LineTracked<R> {
    pub(crate) fn new(inner: R) -> Self {
        Self {
            inner,
            offset: 0,
            line: 1,
            at_line_start: true,
            starts: VecDeque::new(),
        }
    }

    /// Line of the record the csv parser started reading at byte `byte`;
    /// `None` when the bytes were not seen (cannot happen for a record the
    /// parser returned, kept as a fallback).
    pub(crate) fn line_at(&mut self, byte: u64) -> Option<u64> {
        while self.starts.front().is_some_and(|&(off, _)| off < byte) {
            self.starts.pop_front();
        }
        self.starts.front().map(|&(_, line)| line)
    }
}

impl<R: Read> Read for LineTracked<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let n = self.inner.read(buf)?;
        for (i, &b) in buf[..n].iter().enumerate() {
            match b {
                b'\n' => {
                    self.line += 1;
                    self.at_line_start = true;
                }
                b'\r' => {}
                _ if self.at_line_start => {
                    self.starts.push_back((self.offset + i as u64, self.line));
                    self.at_line_start = false;
                }
                _ => {}
            }
        }
        self.offset += n as u64;
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn content_starts_skip_blank_and_crlf_lines() {
        let mut r = LineTracked::new(&b"t,a\r\n0,1\r\n\r\n1,3\n"[..]);
        let mut sink = Vec::new();
        r.read_to_end(&mut sink).expect("in memory");
        // csv says the third record starts at byte 10 (the blank line).
        assert_eq!(r.line_at(0), Some(1));
        assert_eq!(r.line_at(4), Some(2));
        assert_eq!(r.line_at(10), Some(4));
        assert_eq!(r.line_at(100), None);
    }
}
