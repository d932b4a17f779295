//! The mutations: byte edits, tokens that mean something to one of our formats (quotes,
//! brackets, section headers, extreme numbers, line and comment terminators, direction
//! overrides), line splices between seeds and, for JSON, edits of the parsed tree.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::Value;

/// Tokens worth inserting: the syntax of .fis, CSV and JSON, numbers at the edges of
/// f64/usize/i32, and text that breaks comments or display.
const TOKENS: &[&str] = &[
    "'",
    "\"",
    "[",
    "]",
    "{",
    "}",
    ",",
    ":",
    "=",
    "(",
    ")",
    "\n",
    "\r\n",
    "\r",
    "\\",
    "*/",
    "/*",
    "//",
    "??/",
    "%",
    "#",
    " ",
    "\t",
    "\0",
    "\u{202e}",
    "\u{2028}",
    "\u{feff}",
    "中",
    "é",
    "0",
    "-0",
    "1",
    "-1",
    "0.5",
    "2",
    "3",
    "5",
    "1e308",
    "-1e308",
    "1e999",
    "1e-320",
    "-1e-320",
    "NaN",
    "nan",
    "inf",
    "-inf",
    "Infinity",
    "99999999999",
    "4294967297",
    "2147483648",
    "-2147483649",
    "18446744073709551616",
    "1048577",
    "null",
    "true",
    "false",
    "[System]",
    "[Input1]",
    "[Input3]",
    "[Output1]",
    "[Rules]",
    "NumInputs=",
    "NumMFs=",
    "NumRules=",
    "NumOutputs=",
    "MF1=",
    "Name=",
    "Range=",
    "Type='sugeno'",
    "'trimf',",
    "'gbellmf',",
    "'linear',",
    "'constant',",
    "1 1, 1 (1) : 1",
    "e,de,u",
    "\"seed\": ",
    "\"version\": 1",
    "{\"a\": 1, \"a\": 2}",
];

/// Numbers at the edges: of f64, of integer types, of the limits the readers state.
const NUMBERS: &[&str] = &[
    "0",
    "-0",
    "1",
    "-1",
    "0.5",
    "2",
    "3",
    "5",
    "33",
    "1e308",
    "-1e308",
    "1e999",
    "1e-320",
    "NaN",
    "inf",
    "-inf",
    "99999999999",
    "4294967297",
    "2147483648",
    "-2147483649",
    "18446744073709551616",
    "1048577",
    "1025",
    "10001",
    "1e-9",
    "0x10",
];

/// A seeded stream of mutated inputs.
pub struct Mutator {
    rng: ChaCha8Rng,
}

impl Mutator {
    /// A stream determined by `seed`.
    pub fn new(seed: u64) -> Mutator {
        Mutator {
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }

    /// The next input: a seed with one to four edits (tree edits first for JSON).
    pub fn next(&mut self, seeds: &[Vec<u8>], json: bool) -> Vec<u8> {
        let mut x = seeds[self.rng.gen_range(0..seeds.len())].clone();
        if json && self.rng.gen_bool(0.6) {
            if let Ok(mut v) = serde_json::from_slice::<Value>(&x) {
                for _ in 0..self.rng.gen_range(1..=3) {
                    self.edit_tree(&mut v, 0);
                }
                x = serde_json::to_vec_pretty(&v).unwrap();
                if self.rng.gen_bool(0.7) {
                    return x;
                }
            }
        }
        for _ in 0..self.rng.gen_range(1..=4) {
            self.edit_bytes(&mut x, seeds);
        }
        x
    }

    /// The byte range of a random line of `x` (with its newline).
    fn pick_line(&mut self, x: &[u8]) -> (usize, usize) {
        let lines = line_starts(x);
        let k = self.rng.gen_range(0..lines.len());
        (lines[k], lines.get(k + 1).copied().unwrap_or(x.len()))
    }

    fn pos(&mut self, x: &[u8]) -> usize {
        self.rng.gen_range(0..=x.len())
    }

    fn edit_bytes(&mut self, x: &mut Vec<u8>, seeds: &[Vec<u8>]) {
        match self.rng.gen_range(0..9) {
            0 if !x.is_empty() => {
                let i = self.rng.gen_range(0..x.len());
                x[i] ^= 1 << self.rng.gen_range(0..8);
            }
            1 | 2 => {
                let t = TOKENS[self.rng.gen_range(0..TOKENS.len())];
                let i = self.pos(x);
                x.splice(i..i, t.bytes());
            }
            3 if !x.is_empty() => {
                let i = self.rng.gen_range(0..x.len());
                let len = self.rng.gen_range(1..=16.min(x.len() - i));
                x.drain(i..i + len);
            }
            4 => {
                // Replace a number with an extreme one.
                let starts: Vec<usize> = (0..x.len())
                    .filter(|&i| x[i].is_ascii_digit() && (i == 0 || !x[i - 1].is_ascii_digit()))
                    .collect();
                if let Some(&i) = starts.get(self.rng.gen_range(0..starts.len().max(1))) {
                    let mut j = i;
                    while j < x.len() && (x[j].is_ascii_digit() || x[j] == b'.' || x[j] == b'e') {
                        j += 1;
                    }
                    let t = NUMBERS[self.rng.gen_range(0..NUMBERS.len())];
                    x.splice(i..j, t.bytes());
                }
            }
            5 => {
                // Duplicate or drop a whole line.
                let (a, b) = self.pick_line(x);
                if self.rng.gen_bool(0.5) {
                    let line = x[a..b].to_vec();
                    x.splice(a..a, line);
                } else {
                    x.drain(a..b);
                }
            }
            6 => {
                // A line from another seed.
                let other = &seeds[self.rng.gen_range(0..seeds.len())];
                let (a, b) = self.pick_line(other);
                let (at, _) = self.pick_line(x);
                x.splice(at..at, other[a..b].iter().copied());
            }
            7 => {
                let i = self.pos(x);
                x.truncate(i);
            }
            _ => {
                // A long run: a long name, a long number, deep nesting.
                let t = TOKENS[self.rng.gen_range(0..TOKENS.len())];
                let n = self.rng.gen_range(2..400);
                let i = self.pos(x);
                x.splice(i..i, t.repeat(n).into_bytes());
            }
        }
    }

    fn value(&mut self) -> Value {
        match self.rng.gen_range(0..14) {
            0 => Value::Null,
            1 => Value::Bool(self.rng.gen()),
            2 => serde_json::json!(0),
            3 => serde_json::json!(-1),
            4 => serde_json::json!(1e308),
            5 => serde_json::json!(-1e-310),
            6 => serde_json::json!(u64::MAX),
            7 => serde_json::json!(i64::MIN),
            8 => serde_json::json!(self.rng.gen_range(-3.0..3.0)),
            9 => serde_json::json!(self.rng.gen_range(0..2_000_000u64)),
            10 => Value::String(TOKENS[self.rng.gen_range(0..TOKENS.len())].repeat(3)),
            11 => Value::Array(vec![]),
            12 => serde_json::json!({}),
            _ => serde_json::json!([1, 2, 3]),
        }
    }

    /// Replaces, removes or adds one node somewhere in the tree.
    fn edit_tree(&mut self, v: &mut Value, depth: usize) {
        let descend = depth < 6 && self.rng.gen_bool(0.7);
        match v {
            Value::Object(map) if !map.is_empty() => {
                let keys: Vec<String> = map.keys().cloned().collect();
                let k = keys[self.rng.gen_range(0..keys.len())].clone();
                if descend {
                    self.edit_tree(map.get_mut(&k).unwrap(), depth + 1);
                } else {
                    match self.rng.gen_range(0..4) {
                        0 => {
                            map.remove(&k);
                        }
                        1 => {
                            map.insert(format!("{k}_"), self.value());
                        }
                        _ => {
                            let nv = self.value();
                            map.insert(k, nv);
                        }
                    }
                }
            }
            Value::Array(a) if !a.is_empty() => {
                let i = self.rng.gen_range(0..a.len());
                if descend {
                    self.edit_tree(&mut a[i], depth + 1);
                } else {
                    match self.rng.gen_range(0..4) {
                        0 => {
                            a.remove(i);
                        }
                        1 => {
                            let c = a[i].clone();
                            a.insert(i, c);
                        }
                        _ => a[i] = self.value(),
                    }
                }
            }
            _ => *v = self.value(),
        }
    }
}

/// Byte offsets at which the lines of `x` start (at least one).
fn line_starts(x: &[u8]) -> Vec<usize> {
    let mut v = vec![0];
    v.extend((0..x.len()).filter(|&i| x[i] == b'\n').map(|i| i + 1));
    v.retain(|&i| i <= x.len());
    v
}
