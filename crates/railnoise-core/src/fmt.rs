//! Numbers and user text as messages show them: one formatter for every crate's errors.

/// A number printed short: at most six significant digits, exponent form outside
/// [1e-4, 1e7) (`1e300`, not 301 digits), `NaN`, `inf`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Short(pub f64);

impl std::fmt::Display for Short {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let x = self.0;
        if x.is_nan() {
            return f.write_str("NaN");
        }
        if x.is_infinite() {
            return f.write_str(if x > 0.0 { "inf" } else { "-inf" });
        }
        if x == 0.0 {
            return f.write_str("0");
        }
        let a = x.abs();
        if (1e-4..1e7).contains(&a) {
            let decimals = (5 - a.log10().floor() as i32).max(0) as usize;
            let t = format!("{x:.decimals$}");
            let t = if t.contains('.') {
                t.trim_end_matches('0').trim_end_matches('.')
            } else {
                &t
            };
            f.write_str(t)
        } else {
            let t = format!("{x:.5e}");
            let (m, e) = t.split_once('e').unwrap_or((&t, "0"));
            let m = if m.contains('.') {
                m.trim_end_matches('0').trim_end_matches('.')
            } else {
                m
            };
            write!(f, "{m}e{e}")
        }
    }
}

impl Short {
    /// A byte count with three significant digits and a decimal unit (`9.14 GB`).
    pub fn bytes(self) -> String {
        let units = ["B", "kB", "MB", "GB", "TB", "PB"];
        let mut v = self.0;
        let mut u = 0;
        while v.abs() >= 1000.0 && u + 1 < units.len() {
            v /= 1000.0;
            u += 1;
        }
        let digits = if v.abs() >= 100.0 {
            0
        } else if v.abs() >= 10.0 {
            1
        } else {
            2
        };
        let t = format!("{v:.digits$}");
        let t = if t.contains('.') {
            t.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            t
        };
        format!("{t} {}", units[u])
    }
}

/// User text quoted for a message: control characters and invalid bytes escaped, at most
/// 60 characters, so binary garbage is never echoed to the terminal.
pub fn quote_input(text: &str) -> String {
    let mut s: String = text.chars().take(60).collect();
    if text.chars().nth(60).is_some() {
        s.push('…');
    }
    format!("{s:?}")
}

/// Text for a Markdown (or HTML) report: the characters that start markup are escaped,
/// control characters dropped, so a scenario's names cannot inject links, tables or tags.
pub fn escape_markdown(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '&' => out.push_str("&amp;"),
            '\\' | '`' | '*' | '_' | '[' | ']' | '(' | ')' | '#' | '|' | '!' | '{' | '}' | '~' => {
                out.push('\\');
                out.push(c);
            }
            '\n' | '\r' | '\t' => out.push(' '),
            c if c.is_control() => {}
            c => out.push(c),
        }
    }
    out
}

/// A message with every long number in it (more than 16 characters, as serde prints `1e300`
/// in full) rewritten in [`Short`] form, so an error never carries 301 digits.
pub fn shorten_numbers(text: &str) -> String {
    let is_num = |c: char| c.is_ascii_digit() || c == '.';
    let mut out = String::with_capacity(text.len());
    let mut run = String::new();
    let flush = |run: &mut String, out: &mut String| {
        match run.parse::<f64>() {
            Ok(v) if run.len() > 16 => out.push_str(&Short(v).to_string()),
            _ => out.push_str(run),
        }
        run.clear();
    };
    for c in text.chars() {
        if is_num(c) {
            run.push(c);
        } else {
            flush(&mut run, &mut out);
            out.push(c);
        }
    }
    flush(&mut run, &mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short() {
        let cases = [
            (1e300, "1e300"),
            (-1e300, "-1e300"),
            (125000.0, "125000"),
            (0.02, "0.02"),
            (1.0 / 3.0, "0.333333"),
            (2.5e-7, "2.5e-7"),
            (12345678.9, "1.23457e7"),
            (f64::INFINITY, "inf"),
            (f64::NAN, "NaN"),
            (0.0, "0"),
            (350.0, "350"),
            (99.99999999, "100"),
        ];
        for (x, want) in cases {
            assert_eq!(Short(x).to_string(), want, "{x:e}");
        }
        assert_eq!(Short(9.144721152e9).bytes(), "9.14 GB");
        assert_eq!(Short(512.0).bytes(), "512 B");
    }

    #[test]
    fn user_text_is_quoted_and_escaped() {
        assert_eq!(quote_input("a\u{1b}[2Jb"), "\"a\\u{1b}[2Jb\"");
        assert_eq!(quote_input(&"x".repeat(100)).chars().count(), 63);
        assert_eq!(
            escape_markdown("<script>[x](http://e) | *b*"),
            "&lt;script&gt;\\[x\\]\\(http://e\\) \\| \\*b\\*"
        );
    }

    #[test]
    fn long_numbers_in_messages_are_shortened() {
        let m = format!(
            "invalid type: floating point `{:.1}`, expected a string",
            1e300
        );
        let short = super::shorten_numbers(&m);
        assert_eq!(
            short,
            "invalid type: floating point `1e300`, expected a string"
        );
        assert_eq!(
            super::shorten_numbers("line 191, column 8: 0.25"),
            "line 191, column 8: 0.25"
        );
    }
}
