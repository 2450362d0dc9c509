//! Reads back a text printout of `dyngen print` and evaluates its assignments in f64: an
//! independent check that what is printed is the model (written without the generator's
//! parser).
//!
//! Every `  name = expression` line (continuations indented further, starting with `+ ` or
//! `- `) is evaluated in order, over the values given and the names assigned before it.
//! Expressions use `+ - * /`, parentheses, `sqrt(…)` and `^` with an integer exponent;
//! `sgn(qd1)` is a name.

use std::collections::HashMap;

/// The assignments of a printout, in order: (name, expression text).
pub fn assignments(text: &str) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = Vec::new();
    for line in text.lines() {
        if let Some(rest) = line.strip_prefix("  ") {
            if rest.starts_with(' ') {
                let last = out.last_mut().expect("a continuation follows an entry");
                last.1.push(' ');
                last.1.push_str(rest.trim());
            } else if let Some((name, expr)) = rest.split_once(" = ") {
                out.push((name.to_string(), expr.to_string()));
            }
        }
    }
    out
}

/// Evaluates every assignment of `text` in order, starting from `values`; returns all the
/// names with their values (`values` included).
///
/// # Panics
/// On a name without a value or text that does not parse, naming the assignment.
pub fn evaluate(text: &str, values: &HashMap<String, f64>) -> HashMap<String, f64> {
    let mut env = values.clone();
    for (name, expr) in assignments(text) {
        let v = Parser::new(&expr, &env)
            .parse()
            .unwrap_or_else(|e| panic!("`{name} = {expr}`: {e}"));
        env.insert(name, v);
    }
    env
}

struct Parser<'a> {
    s: &'a [u8],
    at: usize,
    env: &'a HashMap<String, f64>,
}

impl<'a> Parser<'a> {
    fn new(s: &'a str, env: &'a HashMap<String, f64>) -> Parser<'a> {
        Parser {
            s: s.as_bytes(),
            at: 0,
            env,
        }
    }

    fn parse(mut self) -> Result<f64, String> {
        let v = self.sum()?;
        self.space();
        if self.at != self.s.len() {
            return Err(format!("unexpected text at byte {}", self.at));
        }
        Ok(v)
    }

    fn space(&mut self) {
        while self.s.get(self.at) == Some(&b' ') {
            self.at += 1;
        }
    }

    fn peek(&mut self) -> Option<u8> {
        self.space();
        self.s.get(self.at).copied()
    }

    fn sum(&mut self) -> Result<f64, String> {
        let mut v = self.product()?;
        while let Some(c @ (b'+' | b'-')) = self.peek() {
            self.at += 1;
            let t = self.product()?;
            v = if c == b'+' { v + t } else { v - t };
        }
        Ok(v)
    }

    fn product(&mut self) -> Result<f64, String> {
        let mut v = self.power()?;
        while let Some(c @ (b'*' | b'/')) = self.peek() {
            self.at += 1;
            let f = self.power()?;
            v = if c == b'*' { v * f } else { v / f };
        }
        Ok(v)
    }

    fn power(&mut self) -> Result<f64, String> {
        let v = self.unary()?;
        if self.peek() == Some(b'^') {
            self.at += 1;
            let start = self.at;
            while self.s.get(self.at).is_some_and(u8::is_ascii_digit) {
                self.at += 1;
            }
            let k: i32 = std::str::from_utf8(&self.s[start..self.at])
                .expect("ascii")
                .parse()
                .map_err(|e| format!("exponent: {e}"))?;
            return Ok(v.powi(k));
        }
        Ok(v)
    }

    fn unary(&mut self) -> Result<f64, String> {
        match self.peek() {
            Some(b'-') => {
                self.at += 1;
                Ok(-self.unary()?)
            }
            Some(b'(') => {
                self.at += 1;
                let v = self.sum()?;
                self.close()?;
                Ok(v)
            }
            Some(c) if c.is_ascii_digit() || c == b'.' => self.number(),
            Some(c) if c.is_ascii_alphabetic() || c == b'_' => self.name(),
            other => Err(format!(
                "expected a value at byte {}, found {:?}",
                self.at,
                other.map(char::from)
            )),
        }
    }

    fn close(&mut self) -> Result<(), String> {
        if self.peek() != Some(b')') {
            return Err(format!("expected `)` at byte {}", self.at));
        }
        self.at += 1;
        Ok(())
    }

    fn number(&mut self) -> Result<f64, String> {
        let start = self.at;
        while let Some(&c) = self.s.get(self.at) {
            let exp_sign = (c == b'-' || c == b'+')
                && matches!(self.s.get(self.at - 1), Some(b'e' | b'E'))
                && self.at > start;
            if c.is_ascii_digit() || c == b'.' || c == b'e' || c == b'E' || exp_sign {
                self.at += 1;
            } else {
                break;
            }
        }
        let t = std::str::from_utf8(&self.s[start..self.at]).expect("ascii");
        t.parse().map_err(|e| format!("number `{t}`: {e}"))
    }

    fn name(&mut self) -> Result<f64, String> {
        let start = self.at;
        while self
            .s
            .get(self.at)
            .is_some_and(|c| c.is_ascii_alphanumeric() || *c == b'_')
        {
            self.at += 1;
        }
        let mut name = std::str::from_utf8(&self.s[start..self.at])
            .expect("ascii")
            .to_string();
        if self.s.get(self.at) == Some(&b'(') {
            match name.as_str() {
                "sqrt" => {
                    self.at += 1;
                    let v = self.sum()?;
                    self.close()?;
                    return Ok(v.sqrt());
                }
                "sgn" => {
                    let end = self.s[self.at..]
                        .iter()
                        .position(|&c| c == b')')
                        .ok_or("an open `sgn(`")?;
                    name.push_str(
                        std::str::from_utf8(&self.s[self.at..=self.at + end]).expect("ascii"),
                    );
                    self.at += end + 1;
                }
                _ => return Err(format!("unknown function `{name}`")),
            }
        }
        self.env
            .get(&name)
            .copied()
            .ok_or_else(|| format!("`{name}` has no value"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_what_it_should() {
        let text = "# header\n\nB(q):\n  x1 = 2*c1 - -3\n  b11 = x1*(1 + s1)/2\n        - 1.5e-1*qd1^2\n  f1 = sgn(qd1)*sqrt(4)\n";
        let mut v = HashMap::new();
        v.insert("c1".to_string(), 0.5);
        v.insert("s1".to_string(), 0.25);
        v.insert("qd1".to_string(), 2.0);
        v.insert("sgn(qd1)".to_string(), -1.0);
        let env = evaluate(text, &v);
        assert_eq!(env["x1"], 4.0);
        assert_eq!(env["b11"], 4.0 * 1.25 / 2.0 - 0.15 * 4.0);
        assert_eq!(env["f1"], -2.0);
    }
}
