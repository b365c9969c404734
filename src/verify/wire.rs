//! The framing of the messages between a coordinator and its worker
//! processes (`super::workers`): a frame is a 4-byte little-endian length,
//! then that many bytes, the first of them the message's tag.
//!
//! A key design decision is a small hand-written encoding instead of serde
//! with a binary format: the messages are a handful of fixed-width integer
//! lists (keys, state numbers, tags), written and read in one pass with no
//! intermediate values, and lrc has no binary serde format among its
//! dependencies. Every read is checked: a short or oversized frame is an
//! error, never a panic or an allocation the peer chose.

use std::io::{self, Read, Write};

use super::cells::Cells;

/// The largest frame accepted (a block's batches are a few MiB).
pub(super) const MAX_FRAME: usize = 1 << 30;

/// A frame being written: the length is filled in by [`Out::finish`].
pub(super) struct Out(Vec<u8>);

impl Out {
    pub(super) fn new(tag: u8) -> Out {
        let mut v = Vec::with_capacity(64);
        v.extend_from_slice(&[0; 4]);
        v.push(tag);
        Out(v)
    }

    pub(super) fn u8(&mut self, v: u8) -> &mut Out {
        self.0.push(v);
        self
    }

    pub(super) fn u32(&mut self, v: u32) -> &mut Out {
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }

    pub(super) fn i32(&mut self, v: i32) -> &mut Out {
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }

    pub(super) fn u64(&mut self, v: u64) -> &mut Out {
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }

    pub(super) fn key<B: Cells>(&mut self, key: B) -> &mut Out {
        for i in 0..B::WORDS {
            self.u64(key.word(i));
        }
        self
    }

    pub(super) fn reserve(&mut self, bytes: usize) {
        self.0.reserve(bytes);
    }

    /// The frame, its length written.
    pub(super) fn finish(mut self) -> Vec<u8> {
        let len = (self.0.len() - 4) as u32;
        self.0[..4].copy_from_slice(&len.to_le_bytes());
        self.0
    }
}

/// Why a frame does not parse.
#[derive(Debug)]
pub(super) struct Malformed(pub &'static str);

/// A frame being read (its payload, the tag first).
pub(super) struct In<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> In<'a> {
    pub(super) fn new(bytes: &'a [u8]) -> In<'a> {
        In { bytes, at: 0 }
    }

    fn take(&mut self, n: usize) -> Result<&'a [u8], Malformed> {
        if self.bytes.len() - self.at < n {
            return Err(Malformed("a message ends early"));
        }
        let s = &self.bytes[self.at..self.at + n];
        self.at += n;
        Ok(s)
    }

    pub(super) fn u8(&mut self) -> Result<u8, Malformed> {
        Ok(self.take(1)?[0])
    }

    pub(super) fn u32(&mut self) -> Result<u32, Malformed> {
        Ok(u32::from_le_bytes(self.take(4)?.try_into().expect("4 bytes")))
    }

    pub(super) fn i32(&mut self) -> Result<i32, Malformed> {
        Ok(i32::from_le_bytes(self.take(4)?.try_into().expect("4 bytes")))
    }

    pub(super) fn u64(&mut self) -> Result<u64, Malformed> {
        Ok(u64::from_le_bytes(self.take(8)?.try_into().expect("8 bytes")))
    }

    pub(super) fn key<B: Cells>(&mut self) -> Result<B, Malformed> {
        let mut words = [0u64; 4];
        for w in words.iter_mut().take(B::WORDS) {
            *w = self.u64()?;
        }
        Ok(B::from_words(&words[..B::WORDS]))
    }

    /// A count of items of at least `item` bytes each: refused when the
    /// frame cannot hold that many, so a bad count allocates nothing.
    pub(super) fn count(&mut self, item: usize) -> Result<usize, Malformed> {
        let n = self.u32()? as usize;
        if n.saturating_mul(item.max(1)) > self.bytes.len() - self.at {
            return Err(Malformed("a count larger than its message"));
        }
        Ok(n)
    }

    /// Whether every byte was read.
    pub(super) fn end(&self) -> Result<(), Malformed> {
        if self.at == self.bytes.len() {
            Ok(())
        } else {
            Err(Malformed("a message has bytes left over"))
        }
    }
}

/// Reads one frame's payload; `None` at a clean end of the stream (between
/// frames).
pub(super) fn read_frame(r: &mut impl Read) -> io::Result<Option<Vec<u8>>> {
    let mut len = [0u8; 4];
    let mut got = 0;
    while got < 4 {
        match r.read(&mut len[got..]) {
            Ok(0) if got == 0 => return Ok(None),
            Ok(0) => return Err(io::ErrorKind::UnexpectedEof.into()),
            Ok(n) => got += n,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    let len = u32::from_le_bytes(len) as usize;
    if len == 0 || len > MAX_FRAME {
        return Err(io::Error::new(
            io::ErrorKind::InvalidData,
            format!("a frame of {len} bytes"),
        ));
    }
    let mut payload = vec![0u8; len];
    r.read_exact(&mut payload)?;
    Ok(Some(payload))
}

/// Writes a finished frame ([`Out::finish`]).
pub(super) fn write_frame(w: &mut impl Write, frame: &[u8]) -> io::Result<()> {
    w.write_all(frame)?;
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::super::cells::U256;
    use super::*;

    #[test]
    fn frames_round_trip_and_bad_ones_are_refused() {
        let wide = U256::from_words(&[1, 2, 3, u64::MAX]);
        let mut out = Out::new(7);
        out.u8(9).u32(70_000).i32(-5).u64(u64::MAX - 1).key(12345u128 << 64 | 6).key(wide);
        let frame = out.finish();
        let mut r = &frame[..];
        let payload = read_frame(&mut r).unwrap().unwrap();
        assert!(read_frame(&mut r).unwrap().is_none(), "a clean end");
        let mut i = In::new(&payload);
        assert_eq!(i.u8().unwrap(), 7);
        assert_eq!(i.u8().unwrap(), 9);
        assert_eq!(i.u32().unwrap(), 70_000);
        assert_eq!(i.i32().unwrap(), -5);
        assert_eq!(i.u64().unwrap(), u64::MAX - 1);
        assert_eq!(i.key::<u128>().unwrap(), 12345u128 << 64 | 6);
        assert_eq!(i.key::<U256>().unwrap(), wide);
        assert!(i.end().is_ok());
        assert!(i.u8().is_err(), "past the end");
        // A count the frame cannot hold, a cut frame, an oversized length.
        let mut out = Out::new(1);
        out.u32(1 << 30);
        let frame = out.finish();
        let mut i = In::new(&frame[4..]);
        i.u8().unwrap();
        assert!(i.count(4).is_err());
        assert!(read_frame(&mut &frame[..frame.len() - 1]).is_err());
        assert!(read_frame(&mut &u32::MAX.to_le_bytes()[..]).is_err());
    }
}
