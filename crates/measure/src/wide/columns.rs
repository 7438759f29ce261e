//! The `--columns` mapping of a wide table: which column holds the trial, the tension,
//! the phase, the total angle, each notch's angle and each tooth corner's coordinates.
//!
//! `key=COLUMN[,key=COLUMN…]`; a column by its header or as `#k` (1-based position); list
//! keys (`notch`, `x_O2`, `y_O2`, `x_O3`, `y_O3`) take `A|B|C` or a range of adjacent
//! columns `A..D`, in the order given by `--notch-order`.

use std::collections::{BTreeMap, HashMap};

use crate::error::{MeasureError, Result};
use crate::quote::quote_input;

/// Most column positions a message lists.
const MAX_LISTED: usize = 10;

/// Order of the notch columns of a wide table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NotchOrder {
    /// The first column is the notch nearest the base (notch n).
    BaseFirst,
    /// The first column is the most distal notch (notch 1).
    DistalFirst,
}

impl NotchOrder {
    /// Parse `base-first` / `distal-first`.
    pub fn parse(text: &str) -> Result<NotchOrder> {
        match text {
            "base-first" => Ok(NotchOrder::BaseFirst),
            "distal-first" | "tip-first" => Ok(NotchOrder::DistalFirst),
            other => Err(MeasureError::request(
                format!("--notch-order {}", quote_input(other)),
                "use base-first (the first notch column is the notch nearest the base) or distal-first",
            )),
        }
    }

    /// Notch j (1 = distal) of the k-th (0-based) of n columns.
    pub fn notch(&self, k: usize, n: usize) -> usize {
        match self {
            NotchOrder::BaseFirst => n - k,
            NotchOrder::DistalFirst => k + 1,
        }
    }
}

/// A column named in the mapping.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Col {
    /// By header.
    Name(String),
    /// By 1-based position.
    Index(usize),
}

/// One item of a list key.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Item {
    One(Col),
    Range(Col, Col),
}

/// The keys a mapping may hold: single columns, then lists.
const SINGLE: [&str; 4] = ["trial", "phase", "force", "theta"];
const LISTS: [&str; 5] = ["notch", "x_O2", "y_O2", "x_O3", "y_O3"];

/// The `--columns` mapping, parsed but not yet resolved against a header.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct ColumnSpec {
    single: Vec<(&'static str, Col)>,
    lists: Vec<(&'static str, Vec<Item>)>,
}

fn col(text: &str) -> Col {
    match text.strip_prefix('#').and_then(|k| k.parse::<usize>().ok()) {
        Some(k) => Col::Index(k),
        None => Col::Name(text.to_string()),
    }
}

impl ColumnSpec {
    /// Parse `trial=Trial,force=F (N),theta=Total,notch=A..D`.
    pub fn parse(text: &str) -> Result<ColumnSpec> {
        let bad = |m: String| MeasureError::request("--columns", m);
        let mut spec = ColumnSpec::default();
        for part in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
            let (key, value) = part.split_once('=').ok_or_else(|| {
                bad(format!(
                    "{} is not key=COLUMN (keys: {}, {})",
                    quote_input(part),
                    SINGLE.join(", "),
                    LISTS.join(", ")
                ))
            })?;
            let (key, value) = (key.trim(), value.trim());
            if value.is_empty() {
                return Err(bad(format!(
                    "{} names no column",
                    quote_input(&format!("{key}="))
                )));
            }
            let taken =
                spec.single.iter().any(|s| s.0 == key) || spec.lists.iter().any(|s| s.0 == key);
            if taken {
                return Err(bad(format!("{} is mapped twice", quote_input(key))));
            }
            if let Some(k) = SINGLE.iter().find(|k| **k == key) {
                spec.single.push((k, col(value)));
            } else if let Some(k) = LISTS.iter().find(|k| **k == key) {
                let items = value
                    .split('|')
                    .map(str::trim)
                    .map(|v| match v.split_once("..") {
                        Some((a, b)) if !a.trim().is_empty() && !b.trim().is_empty() => {
                            Ok(Item::Range(col(a.trim()), col(b.trim())))
                        }
                        Some(_) => Err(bad(format!("{}: a range is FIRST..LAST", quote_input(v)))),
                        None if v.is_empty() => Err(bad(format!(
                            "{} has an empty item",
                            quote_input(&format!("{key}={value}"))
                        ))),
                        None => Ok(Item::One(col(v))),
                    })
                    .collect::<Result<Vec<_>>>()?;
                spec.lists.push((k, items));
            } else {
                return Err(bad(format!(
                    "unknown key {} (keys: {}, {})",
                    quote_input(key),
                    SINGLE.join(", "),
                    LISTS.join(", ")
                )));
            }
        }
        if !spec.single.iter().any(|s| s.0 == "force") {
            return Err(bad("map the tension column: force=NAME".into()));
        }
        let has_reading = spec.single.iter().any(|s| s.0 == "theta") || !spec.lists.is_empty();
        if !has_reading {
            return Err(bad(
                "map at least one reading: theta=, notch=, or a position list".into(),
            ));
        }
        Ok(spec)
    }

    /// The column indices of the mapping in a table with `headers`. Messages name the
    /// columns as the mapping does (its names quoted, or `#k`), never by the header's own
    /// text: the table may be anything.
    pub(super) fn resolve(&self, file: &str, headers: &[String]) -> Result<Resolved> {
        let err = |m: String| MeasureError::Data {
            file: file.to_string(),
            line: 1,
            column: None,
            message: m,
        };
        // Every header's positions, once (a mapping of many names stays linear).
        let mut by_name: HashMap<&str, Vec<usize>> = HashMap::new();
        for (i, h) in headers.iter().enumerate() {
            by_name.entry(h.as_str()).or_default().push(i);
        }
        let labels = std::cell::RefCell::new(BTreeMap::new());
        let find = |c: &Col| -> Result<usize> {
            let i = match c {
                Col::Index(k) if *k >= 1 && *k <= headers.len() => k - 1,
                Col::Index(k) => {
                    return Err(err(format!(
                        "--columns: column #{k} does not exist: the table has {} columns",
                        headers.len()
                    )));
                }
                Col::Name(name) => match by_name.get(name.as_str()).map(Vec::as_slice) {
                    Some([one]) => *one,
                    None | Some([]) => {
                        return Err(err(format!(
                            "--columns: no column {} in the header ({} columns): name a column exactly as its header cell, or by position #k",
                            quote_input(name),
                            headers.len()
                        )));
                    }
                    Some(many) => {
                        let listed: Vec<String> = many
                            .iter()
                            .take(MAX_LISTED)
                            .map(|i| (i + 1).to_string())
                            .collect();
                        return Err(err(format!(
                            "column {} appears {} times in the header (columns {}{}): ambiguous; name it by position, #k",
                            quote_input(name),
                            many.len(),
                            listed.join(", "),
                            if many.len() > MAX_LISTED { ", …" } else { "" }
                        )));
                    }
                },
            };
            let label = match c {
                Col::Name(name) => quote_input(name),
                Col::Index(k) => format!("#{k}"),
            };
            labels.borrow_mut().insert(i, label);
            Ok(i)
        };
        let single = |key: &str| -> Result<Option<usize>> {
            self.single
                .iter()
                .find(|s| s.0 == key)
                .map(|s| find(&s.1))
                .transpose()
        };
        let list = |key: &str| -> Result<Vec<usize>> {
            let Some((_, items)) = self.lists.iter().find(|s| s.0 == key) else {
                return Ok(Vec::new());
            };
            let mut out = Vec::new();
            for it in items {
                match it {
                    Item::One(c) => out.push(find(c)?),
                    Item::Range(a, b) => {
                        let (i, j) = (find(a)?, find(b)?);
                        if j < i {
                            return Err(err(format!(
                                "--columns {key}: the range ends (column {}) before it starts (column {})",
                                j + 1,
                                i + 1
                            )));
                        }
                        out.extend(i..=j);
                    }
                }
            }
            Ok(out)
        };
        let mut r = Resolved {
            trial: single("trial")?,
            phase: single("phase")?,
            force: single("force")?.ok_or_else(|| err("--columns: no force column".into()))?,
            theta: single("theta")?,
            lists: LISTS.iter().map(|k| list(k)).collect::<Result<Vec<_>>>()?,
            labels: BTreeMap::new(),
        };
        r.labels = labels.into_inner();
        // One column, one meaning.
        let mut used: Vec<(usize, &str)> = Vec::new();
        let named = [
            ("trial", r.trial),
            ("phase", r.phase),
            ("force", Some(r.force)),
            ("theta", r.theta),
        ];
        for (key, c) in named {
            if let Some(c) = c {
                used.push((c, key));
            }
        }
        for (k, l) in r.lists.iter().enumerate() {
            used.extend(l.iter().map(|&c| (c, LISTS[k])));
        }
        used.sort();
        for w in used.windows(2) {
            if w[0].0 == w[1].0 {
                return Err(err(format!(
                    "--columns: column {} is mapped twice ({} and {})",
                    r.label(w[0].0),
                    w[0].1,
                    w[1].1
                )));
            }
        }
        let lens: Vec<(usize, &str)> = r
            .lists
            .iter()
            .enumerate()
            .filter(|(_, l)| !l.is_empty())
            .map(|(k, l)| (l.len(), LISTS[k]))
            .collect();
        if let Some(&(n0, k0)) = lens.first()
            && let Some(&(n1, k1)) = lens.iter().find(|l| l.0 != n0)
        {
            return Err(err(format!(
                "--columns: {k0} has {n0} columns but {k1} has {n1}: every per-notch list needs one column per notch"
            )));
        }
        Ok(r)
    }
}

/// What a value column holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum SlotQuantity {
    Theta,
    /// A per-notch list (index into LISTS) at column position k.
    List(usize, usize),
}

impl SlotQuantity {
    pub(super) fn is_angle(&self) -> bool {
        matches!(self, SlotQuantity::Theta | SlotQuantity::List(0, _))
    }

    /// The measurement-CSV quantity and notch.
    pub(super) fn csv(&self, order: NotchOrder, n: usize) -> (&'static str, Option<usize>) {
        match *self {
            SlotQuantity::Theta => ("theta_deg", None),
            SlotQuantity::List(l, k) => {
                let name = ["theta_j_deg", "x_O2_mm", "y_O2_mm", "x_O3_mm", "y_O3_mm"][l];
                (name, Some(order.notch(k, n)))
            }
        }
    }
}

/// A value column and what it holds.
pub(super) struct Slot {
    pub(super) column: usize,
    pub(super) quantity: SlotQuantity,
}

/// The mapping against one header.
pub(super) struct Resolved {
    pub(super) trial: Option<usize>,
    pub(super) phase: Option<usize>,
    pub(super) force: usize,
    pub(super) theta: Option<usize>,
    /// Columns of each list key, in LISTS order.
    lists: Vec<Vec<usize>>,
    /// How the mapping names each column it named (quoted, or `#k`).
    labels: BTreeMap<usize, String>,
}

impl Resolved {
    /// Column `c` (0-based) for a message: as the mapping named it (its name quoted, at
    /// most 80 characters), else by its position `#k`.
    pub(super) fn label(&self, c: usize) -> String {
        self.labels
            .get(&c)
            .cloned()
            .unwrap_or_else(|| format!("#{}", c + 1))
    }

    /// Notches the per-notch columns cover.
    pub(super) fn notches(&self) -> usize {
        self.lists.iter().map(Vec::len).max().unwrap_or(0)
    }

    /// The value columns, in output order.
    pub(super) fn slots(&self) -> Vec<Slot> {
        let mut out: Vec<Slot> = self
            .theta
            .map(|c| Slot {
                column: c,
                quantity: SlotQuantity::Theta,
            })
            .into_iter()
            .collect();
        for (l, cols) in self.lists.iter().enumerate() {
            out.extend(cols.iter().enumerate().map(|(k, &c)| Slot {
                column: c,
                quantity: SlotQuantity::List(l, k),
            }));
        }
        out
    }

    /// Every column read as a number.
    pub(super) fn numeric(&self) -> impl Iterator<Item = usize> + '_ {
        std::iter::once(self.force)
            .chain(self.theta)
            .chain(self.lists.iter().flatten().copied())
    }

    /// The angle columns (Θ and θ_j).
    pub(super) fn angle_columns(&self) -> Vec<usize> {
        self.theta
            .into_iter()
            .chain(self.lists[0].iter().copied())
            .collect()
    }

    /// The position columns.
    pub(super) fn position_columns(&self) -> Vec<usize> {
        self.lists[1..].iter().flatten().copied().collect()
    }
}
