//! Words over involutive generators (a, b, c, and d for target surfaces).
//!
//! Every generator is its own inverse, so a word is a plain sequence of generator indices; the
//! inverse of a word is its reverse.

use std::fmt;

/// A generator index: 0 = a, 1 = b, 2 = c, 3 = d.
pub type Gen = u8;

/// Letters used to print generators.
pub const GENERATOR_LETTERS: [char; 4] = ['a', 'b', 'c', 'd'];

/// A word in involutions, read left to right.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub struct Word(pub Vec<Gen>);

impl Word {
    /// Parses a word written in the letters a, b, c, d (spaces ignored).
    pub fn parse(text: &str) -> Option<Word> {
        text.chars()
            .filter(|ch| !ch.is_whitespace())
            .map(|ch| {
                GENERATOR_LETTERS
                    .iter()
                    .position(|&l| l == ch)
                    .map(|i| i as Gen)
            })
            .collect::<Option<Vec<_>>>()
            .map(Word)
    }

    /// The number of letters.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// Whether the word is empty (the identity).
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The inverse word (the reverse, since every generator is an involution).
    pub fn inverse(&self) -> Word {
        Word(self.0.iter().rev().copied().collect())
    }

    /// The k-th power (k ≥ 0).
    pub fn pow(&self, k: usize) -> Word {
        Word(self.0.repeat(k))
    }

    /// Concatenation.
    pub fn then(&self, other: &Word) -> Word {
        let mut letters = self.0.clone();
        letters.extend_from_slice(&other.0);
        Word(letters).reduced()
    }

    /// Cancels adjacent equal letters (s·s = 1).
    pub fn reduced(&self) -> Word {
        let mut out: Vec<Gen> = Vec::with_capacity(self.0.len());
        for &g in &self.0 {
            if out.last() == Some(&g) {
                out.pop();
            } else {
                out.push(g);
            }
        }
        Word(out)
    }

    /// Freely and cyclically reduced form: a relator's conjugacy class representative.
    pub fn cyclically_reduced(&self) -> Word {
        let mut w = self.reduced().0;
        while w.len() >= 2 && w[0] == w[w.len() - 1] {
            w.pop();
            w.remove(0);
        }
        Word(w)
    }

    /// Renames generators: letter g becomes `images[g]`.
    pub fn substitute(&self, images: &[Gen]) -> Word {
        Word(self.0.iter().map(|&g| images[g as usize]).collect())
    }

    /// The alternating word (uv)^k, the relator of a corner of order k.
    pub fn dihedral(u: Gen, v: Gen, k: usize) -> Word {
        Word([u, v].repeat(k))
    }
}

impl fmt::Display for Word {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.is_empty() {
            return write!(f, "1");
        }
        for &g in &self.0 {
            write!(f, "{}", GENERATOR_LETTERS[g as usize])?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reduction_cancels_pairs_and_cyclic_ends() {
        let w = Word::parse("abbcac").unwrap();
        assert_eq!(w.reduced().to_string(), "acac");
        assert_eq!(
            Word::parse("cabac")
                .unwrap()
                .cyclically_reduced()
                .to_string(),
            "b"
        );
        assert_eq!(
            Word::parse("abcb")
                .unwrap()
                .cyclically_reduced()
                .to_string(),
            "abcb"
        );
        assert_eq!(Word::parse("abba").unwrap().reduced().to_string(), "1");
    }

    #[test]
    fn inverse_times_word_is_trivial() {
        let w = Word::parse("abcbca").unwrap();
        assert!(w.then(&w.inverse()).is_empty());
    }
}
