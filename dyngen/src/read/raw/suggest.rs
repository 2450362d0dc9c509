//! Suggestions for misspelt keys: the keys each mapping takes, common synonyms, and the
//! closest valid key by edit distance.

/// Optimal string alignment distance (edit distance counting a swap of neighbours as one).
pub(super) fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    d[0] = (0..=b.len()).collect();
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut v = (d[i - 1][j] + 1)
                .min(d[i][j - 1] + 1)
                .min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                v = v.min(d[i - 2][j - 2] + 1);
            }
            d[i][j] = v;
        }
    }
    d[a.len()][b.len()]
}

/// A valid key close to `key`, if there is one.
pub(super) fn suggest<'k>(
    key: &str,
    valid: &[&'k str],
    synonyms: &[(&str, &'k str)],
) -> Option<&'k str> {
    let lower = key.to_lowercase();
    if let Some(&v) = valid.iter().find(|v| **v == lower) {
        return Some(v);
    }
    if let Some(&(_, v)) = synonyms.iter().find(|(s, _)| *s == lower) {
        return Some(v);
    }
    valid
        .iter()
        .map(|v| (edit_distance(&lower, v), *v))
        .filter(|(d, v)| *d <= 2 && 2 * d <= v.chars().count())
        .min_by_key(|(d, _)| *d)
        .map(|(_, v)| v)
}

/// Whether `s` is an identifier `[A-Za-z_][A-Za-z0-9_]*`.
pub(super) fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

pub(super) const TOP_KEYS: &[&str] = &[
    "name",
    "description",
    "source",
    "dh",
    "gravity",
    "params",
    "links",
    "base",
    "tool",
];
pub(super) const TOP_SYNONYMS: &[(&str, &str)] = &[
    ("joints", "links"),
    ("convention", "dh"),
    ("dh_convention", "dh"),
    ("parameters", "params"),
    ("constants", "params"),
    ("g", "gravity"),
];
pub(super) const LINK_KEYS: &[&str] = &[
    "joint",
    "name",
    "a",
    "alpha",
    "d",
    "theta",
    "mass",
    "com",
    "inertia",
    "friction",
    "motor",
    "inertia_check",
    "origin",
    "axis",
    "limits",
    "parent",
];
pub(super) const LINK_SYNONYMS: &[(&str, &str)] = &[
    ("type", "joint"),
    ("kind", "joint"),
    ("m", "mass"),
    ("cm", "com"),
    ("cog", "com"),
    ("center_of_mass", "com"),
    ("centre_of_mass", "com"),
    ("i", "inertia"),
    ("inertia_tensor", "inertia"),
];
pub(super) const FRICTION_KEYS: &[&str] = &["viscous", "coulomb"];
pub(super) const FRICTION_SYNONYMS: &[(&str, &str)] =
    &[("fv", "viscous"), ("fc", "coulomb"), ("fs", "coulomb")];
pub(super) const MOTOR_KEYS: &[&str] = &["inertia", "gear_ratio"];
pub(super) const ORIGIN_KEYS: &[&str] = &["xyz", "rpy"];
pub(super) const LIMIT_KEYS: &[&str] = &["lower", "upper", "velocity", "effort"];
pub(super) const MOTOR_SYNONYMS: &[(&str, &str)] = &[
    ("im", "inertia"),
    ("jm", "inertia"),
    ("ratio", "gear_ratio"),
    ("gear", "gear_ratio"),
    ("kr", "gear_ratio"),
];

pub(super) const EXPR_HINT: &str =
    "write a number such as `0.5` or an expression such as `l1/2`; quote an \
                         expression that YAML would misread (for example one containing `: `)";
