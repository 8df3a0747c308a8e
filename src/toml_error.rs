//! One-line messages for TOML errors: the `toml` crate's own display spans several lines (a
//! caret under the source line), which a one-line error cannot hold.

/// `line N: <what is wrong>` for an error in `text`, or just the message when it has no place.
pub fn one_line(text: &str, e: &toml::de::Error) -> String {
    match e.span() {
        Some(span) => {
            let line = text[..span.start.min(text.len())].matches('\n').count() + 1;
            format!("line {line}: {}", e.message())
        }
        None => e.message().to_owned(),
    }
}

#[cfg(test)]
mod tests {
    #[derive(Debug, serde::Deserialize)]
    #[allow(dead_code)]
    struct T {
        a: i64,
        b: i64,
    }

    #[test]
    fn names_the_line_and_the_problem() {
        let text = "a = 1\nb = \"x\"\n";
        let e = toml::from_str::<T>(text).unwrap_err();
        let m = super::one_line(text, &e);
        assert!(m.starts_with("line 2: ") && !m.contains('\n'), "{m}");
        let e = toml::from_str::<T>("a = 1\n").unwrap_err();
        assert!(super::one_line("a = 1\n", &e).contains("missing field `b`"));
    }
}
