//! The bytes a [`crate::Tree`] owns: one contiguous text with spare room in front of it.
//!
//! The room lets an edit move whichever side of it is shorter: the bytes after it (towards the
//! end, as a plain `Vec` would) or the bytes before it (into the room, or back out of it for a
//! deletion). An edit near either end of a big text then moves next to nothing, and the worst
//! case, the middle, moves half the text.

/// A text with headroom: `bytes[start..]` is the text, `bytes[..start]` room for it to grow
/// towards the front.
#[derive(Clone, Debug, Default)]
pub struct TextBuffer {
    bytes: Vec<u8>,
    start: usize,
}

impl From<Vec<u8>> for TextBuffer {
    /// The text without headroom, taken over without a copy.
    fn from(bytes: Vec<u8>) -> TextBuffer {
        TextBuffer { bytes, start: 0 }
    }
}

impl TextBuffer {
    /// The headroom a buffer for `len` bytes of text is given when it is (re)filled. Using it
    /// up costs one move of the whole text to make room again, so the room is a fixed
    /// fraction of the text: a 256th keeps that move to 256 bytes per byte typed at the front
    /// (one move of a 50 MB file per 200 KB typed there), for 0.4% more memory. The constant
    /// part keeps small files from refilling every few keystrokes.
    pub fn headroom_for(len: usize) -> usize {
        4096 + len / 256
    }

    /// An empty text in `memory`'s allocation (its contents dropped), with `headroom` bytes
    /// of room in front and space for `capacity` bytes of text, and as much again as the
    /// headroom behind it: without room there, the first byte typed in the back half of a
    /// fresh buffer would move the whole text into a new allocation (3.5 ms of page faults on
    /// 5 MB).
    pub fn empty_in(memory: Vec<u8>, headroom: usize, capacity: usize) -> TextBuffer {
        let mut bytes = memory;
        bytes.clear();
        bytes.reserve_exact(headroom + capacity + TextBuffer::headroom_for(capacity));
        bytes.resize(headroom, 0);
        TextBuffer {
            bytes,
            start: headroom,
        }
    }

    pub fn text(&self) -> &[u8] {
        &self.bytes[self.start..]
    }

    pub fn len(&self) -> usize {
        self.bytes.len() - self.start
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Bytes of room in front of the text.
    pub fn headroom(&self) -> usize {
        self.start
    }

    /// The allocation, for a caller that only wants the memory (the text is not kept).
    pub fn into_memory(self) -> Vec<u8> {
        self.bytes
    }

    /// The text as a plain `Vec`: free without headroom, otherwise the text moves to the front.
    pub fn into_vec(mut self) -> Vec<u8> {
        self.bytes.drain(..self.start);
        self.bytes
    }

    /// Appends bytes to the end of the text.
    pub fn extend_from_slice(&mut self, more: &[u8]) {
        self.bytes.extend_from_slice(more);
    }

    /// Replaces `text[start..end]` with `new_len` bytes and returns them for the caller to
    /// write (until then they hold whatever was there). The shorter side of the edit moves;
    /// when that is the front and the headroom cannot take it, the whole text moves once to
    /// make new headroom ([`TextBuffer::headroom_for`]).
    pub fn replace(&mut self, start: usize, end: usize, new_len: usize) -> &mut [u8] {
        assert!(start <= end && end <= self.len(), "a range inside the text");
        let (before, after) = (start, self.len() - end);
        let old_len = end - start;
        if new_len != old_len {
            if before < after {
                self.move_front(before, old_len, new_len);
            } else {
                self.move_back(end, old_len, new_len);
            }
        }
        let at = self.start + start;
        &mut self.bytes[at..at + new_len]
    }

    /// Moves the `before` bytes in front of an edit by its change of length.
    fn move_front(&mut self, before: usize, old_len: usize, new_len: usize) {
        let head = self.start..self.start + before;
        if new_len < old_len {
            let shift = old_len - new_len;
            self.bytes.copy_within(head, self.start + shift);
            self.start += shift;
            return;
        }
        let grow = new_len - old_len;
        if grow > self.start {
            self.make_headroom(grow);
        }
        let head = self.start..self.start + before;
        self.bytes.copy_within(head, self.start - grow);
        self.start -= grow;
    }

    /// Moves the bytes after an edit ending at `end` by its change of length.
    fn move_back(&mut self, end: usize, old_len: usize, new_len: usize) {
        let tail = self.start + end..self.bytes.len();
        let to = self.start + end - old_len + new_len;
        if new_len > old_len {
            // Out of room at the back: room for as much typing again as the front gets, so
            // that the move is as rare there (and the allocation does not double).
            let grow = new_len - old_len;
            if self.bytes.len() + grow > self.bytes.capacity() {
                self.bytes
                    .reserve_exact(grow + TextBuffer::headroom_for(self.len()));
            }
            self.bytes.resize(self.bytes.len() + grow, 0);
            self.bytes.copy_within(tail, to);
        } else {
            self.bytes.copy_within(tail, to);
            self.bytes.truncate(self.bytes.len() - (old_len - new_len));
        }
    }

    /// Moves the whole text back so that at least `needed` bytes (and the usual headroom for
    /// its length) are free in front of it.
    fn make_headroom(&mut self, needed: usize) {
        let len = self.len();
        let room = needed + TextBuffer::headroom_for(len);
        let grow = room - self.start;
        self.bytes.reserve_exact(grow);
        let old_end = self.bytes.len();
        self.bytes.resize(old_end + grow, 0);
        self.bytes.copy_within(self.start..old_end, room);
        self.start = room;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn buffer(headroom: usize, text: &[u8]) -> TextBuffer {
        let mut b = TextBuffer::empty_in(Vec::new(), headroom, text.len());
        b.extend_from_slice(text);
        b
    }

    fn replace(b: &mut TextBuffer, start: usize, end: usize, with: &[u8]) {
        b.replace(start, end, with.len()).copy_from_slice(with);
    }

    #[test]
    fn an_insertion_near_the_start_moves_the_front_into_the_headroom() {
        let mut b = buffer(4, b"0123456789");
        replace(&mut b, 1, 1, b"ab");
        assert_eq!(b.text(), b"0ab123456789");
        assert_eq!(b.headroom(), 2, "the front took two bytes of room");
        assert_eq!(b.bytes.len(), 14, "the end did not move");
    }

    #[test]
    fn an_insertion_near_the_end_moves_the_back() {
        let mut b = buffer(4, b"0123456789");
        replace(&mut b, 8, 9, b"xyz");
        assert_eq!(b.text(), b"01234567xyz9");
        assert_eq!(b.headroom(), 4);
    }

    #[test]
    fn a_deletion_at_the_start_gives_its_bytes_to_the_headroom() {
        let mut b = buffer(0, b"0123456789");
        replace(&mut b, 0, 3, b"");
        assert_eq!(b.text(), b"3456789");
        assert_eq!(b.headroom(), 3);
        replace(&mut b, 1, 2, b"");
        assert_eq!(b.text(), b"356789");
        assert_eq!(b.headroom(), 4);
        // The room a deletion left is used by the next insertion in front.
        replace(&mut b, 0, 0, b"abcd");
        assert_eq!(b.text(), b"abcd356789");
        assert_eq!(b.headroom(), 0);
    }

    #[test]
    fn running_out_of_headroom_makes_new_room_once() {
        let text: Vec<u8> = (0..100u8).collect();
        let mut b = buffer(2, &text);
        let mut expected = text.clone();
        replace(&mut b, 1, 1, b"ab");
        expected.splice(1..1, *b"ab");
        assert_eq!((b.text(), b.headroom()), (&expected[..], 0));
        replace(&mut b, 3, 3, b"xyz");
        expected.splice(3..3, *b"xyz");
        assert_eq!(b.text(), &expected[..]);
        let refilled = b.headroom();
        assert_eq!(refilled, TextBuffer::headroom_for(102));
        replace(&mut b, 0, 1, b"12");
        expected.splice(0..1, *b"12");
        assert_eq!(b.text(), &expected[..]);
        assert_eq!(
            b.headroom(),
            refilled - 1,
            "the new room is used, not made again"
        );
    }

    #[test]
    fn equal_lengths_move_nothing_and_the_text_comes_back() {
        let mut b = buffer(3, b"hello world");
        replace(&mut b, 6, 11, b"there");
        assert_eq!(b.text(), b"hello there");
        assert_eq!(b.headroom(), 3);
        assert_eq!(b.clone().into_vec(), b"hello there");
        assert_eq!(TextBuffer::from(b"abc".to_vec()).into_vec(), b"abc");
    }
}
