//! Conder's list of (2,p,q) triangle-group quotients, as shipped in `data/`, and its relator syntax.
//!
//! Relators are words in x, y, z (`x^2, (y * z^-1)^2, …`) with x² = y^p = z^q = xyz = 1; they are
//! rewritten over the reflections with x → ca, y → ab, z → bc (docs/design.md §2).

use super::{CatalogueError, MapEntry, Source};
use crate::group::{Gen, Word};

/// The shipped copy of the list, with its attribution header.
pub const CONDER_TSV: &str = include_str!("../../data/conder-2pq-genus2-101.tsv");

const A: Gen = 0;
const B: Gen = 1;
const C: Gen = 2;

/// Parses the whole list. Every line must parse: a malformed line is an error naming it.
pub fn parse_list(text: &str, file: &str) -> Result<Vec<MapEntry>, CatalogueError> {
    let mut entries = Vec::new();
    let mut header_seen = false;
    for (index, line) in text.lines().enumerate() {
        let number = index + 1;
        if line.starts_with('#') || line.trim().is_empty() {
            continue;
        }
        if !header_seen {
            header_seen = true;
            if line.starts_with("name\t") {
                continue;
            }
        }
        let error = |message: String| CatalogueError::Line {
            file: file.to_string(),
            line: number,
            message,
        };
        entries.push(parse_line(line).map_err(error)?);
    }
    // Chiral entries are numbered within their genus in the list's order, as Conder numbers his
    // chiral maps: Cg.i, i from 1.
    let mut counts: std::collections::HashMap<u32, usize> = std::collections::HashMap::new();
    for entry in entries.iter_mut().filter(|e| !e.listed_reflexible) {
        let i = counts.entry(entry.genus).or_insert(0);
        *i += 1;
        entry.name = format!("C{}.{i}", entry.genus);
    }
    Ok(entries)
}

fn parse_line(line: &str) -> Result<MapEntry, String> {
    let fields: Vec<&str> = line.split('\t').collect();
    if fields.len() != 8 {
        return Err(format!(
            "expected 8 tab-separated fields (name, tgq, genus, p, q, order, action, relators), found {}",
            fields.len()
        ));
    }
    let number = |i: usize, what: &str| -> Result<u64, String> {
        fields[i]
            .trim()
            .parse::<u64>()
            .map_err(|_| format!("{what} must be a positive integer, found {:?}", fields[i]))
    };
    let genus = number(2, "genus")? as u32;
    let p = number(3, "p")? as u32;
    let q = number(4, "q")? as u32;
    let order = number(5, "order")?;
    let action = fields[6].trim();
    let (kind, flags) = action
        .split_once('[')
        .map(|(k, rest)| (k, rest.trim_end_matches(']')))
        .unwrap_or((action, ""));
    let reflexible = match kind {
        "reflexible" => true,
        "chiral" => false,
        other => {
            return Err(format!(
                "action must be reflexible or chiral, found {other:?}"
            ));
        }
    };
    if reflexible != flags.split(',').any(|f| f == "m") {
        return Err(format!(
            "action {action:?}: a reflexible entry carries the flag m and a chiral one does not"
        ));
    }
    let self_dual_flag = flags.split(',').any(|f| f == "n");
    let tgq = fields[1].trim().to_string();
    let name = match fields[0].trim() {
        // Named by its rank in its genus once the whole list is read (parse_list).
        "-" if !reflexible => String::new(),
        n if reflexible && n.starts_with('R') => n.to_string(),
        n => {
            return Err(format!(
                "name {n:?} does not fit the action {action:?} (reflexible maps are Rg.i, chiral '-')"
            ));
        }
    };
    let mut relators = vec![
        Word::dihedral(A, B, p as usize),
        Word::dihedral(B, C, q as usize),
        Word::dihedral(C, A, 2),
    ];
    for text in fields[7].split(',') {
        let xyz =
            parse_relator(text.trim()).map_err(|e| format!("relator {:?}: {e}", text.trim()))?;
        let w = reflection_word(&xyz).cyclically_reduced();
        if !w.is_empty() && !relators.contains(&w) {
            relators.push(w);
        }
    }
    Ok(MapEntry {
        name,
        genus,
        p,
        q,
        rotation_order: order,
        listed_reflexible: reflexible,
        listed_self_dual: self_dual_flag,
        relators,
        source: Source::Conder {
            tgq,
            relators: fields[7].trim().to_string(),
        },
    })
}

/// A letter of a word in x, y, z with its exponent sign.
type Syllable = (char, bool);

/// Parses `factor ('*' factor)*`, factor = atom ('^' int)?, atom = x | y | z | '(' word ')'.
pub fn parse_relator(text: &str) -> Result<Vec<Syllable>, String> {
    let chars: Vec<char> = text.chars().filter(|c| !c.is_whitespace()).collect();
    let mut pos = 0;
    let w = parse_product(&chars, &mut pos)?;
    if pos != chars.len() {
        return Err(format!("unexpected {:?} at position {pos}", chars[pos]));
    }
    if w.is_empty() {
        return Err("empty relator".to_string());
    }
    Ok(w)
}

fn parse_product(chars: &[char], pos: &mut usize) -> Result<Vec<Syllable>, String> {
    let mut out = parse_factor(chars, pos)?;
    while *pos < chars.len() && chars[*pos] == '*' {
        *pos += 1;
        out.extend(parse_factor(chars, pos)?);
    }
    Ok(out)
}

fn parse_factor(chars: &[char], pos: &mut usize) -> Result<Vec<Syllable>, String> {
    let atom = match chars.get(*pos) {
        Some(&c @ ('x' | 'y' | 'z')) => {
            *pos += 1;
            vec![(c, true)]
        }
        Some('(') => {
            *pos += 1;
            let inner = parse_product(chars, pos)?;
            if chars.get(*pos) != Some(&')') {
                return Err(format!("expected ')' at position {pos}"));
            }
            *pos += 1;
            inner
        }
        Some(c) => {
            return Err(format!(
                "expected x, y, z or '(' at position {pos}, found {c:?}"
            ));
        }
        None => return Err("expected x, y, z or '(' at the end".to_string()),
    };
    if chars.get(*pos) != Some(&'^') {
        return Ok(atom);
    }
    *pos += 1;
    let start = *pos;
    if chars.get(*pos) == Some(&'-') {
        *pos += 1;
    }
    while chars.get(*pos).is_some_and(|c| c.is_ascii_digit()) {
        *pos += 1;
    }
    let exponent: i64 = chars[start..*pos]
        .iter()
        .collect::<String>()
        .parse()
        .map_err(|_| format!("expected an integer exponent at position {start}"))?;
    let base: Vec<Syllable> = if exponent < 0 {
        atom.iter().rev().map(|&(c, s)| (c, !s)).collect()
    } else {
        atom
    };
    Ok(base.repeat(exponent.unsigned_abs() as usize))
}

/// Rewrites a word in x, y, z over the reflections: x → ca, y → ab, z → bc.
pub fn reflection_word(xyz: &[Syllable]) -> Word {
    let mut letters = Vec::with_capacity(2 * xyz.len());
    for &(c, positive) in xyz {
        let (u, v) = match c {
            'x' => (C, A),
            'y' => (A, B),
            _ => (B, C),
        };
        if positive {
            letters.extend([u, v]);
        } else {
            letters.extend([v, u]);
        }
    }
    Word(letters).reduced()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rewrite(text: &str) -> String {
        reflection_word(&parse_relator(text).unwrap()).to_string()
    }

    #[test]
    fn substitution_follows_the_design_card() {
        assert_eq!(rewrite("x"), "ca");
        assert_eq!(rewrite("y^-1"), "ba");
        assert_eq!(rewrite("z^2"), "bcbc");
        // xyz = ca·ab·bc collapses to the identity.
        assert_eq!(rewrite("x * y * z"), "1");
        assert_eq!(rewrite("(y * z^-1)^2"), "abcbabcb");
    }

    #[test]
    fn malformed_relators_are_rejected_with_a_position() {
        for bad in ["", "x *", "(x * y", "w^2", "x^", "x^-", "x y"] {
            assert!(parse_relator(bad).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn malformed_line_names_its_number() {
        let text = "# header\nname\ttgq\tgenus\tp\tq\torder\taction\trelators\n\
                    R2.1\t2.1\t2\t3\t8\t48\treflexible[m]\tx^2, y^3\n\
                    R2.2\t2.2\t2\tfour\t6\t24\treflexible[m]\tx^2\n";
        let err = parse_list(text, "list.tsv").unwrap_err();
        let message = err.to_string();
        assert!(message.contains("list.tsv:4"), "{message}");
        assert!(
            message.contains("p must be a positive integer"),
            "{message}"
        );
    }
}
