//! A small structural check of generated SVG, used by the tests and by the report before it
//! inlines a panel: one `<svg>` root, every tag closed in order, no non-finite number written.
//!
//! Written by hand because a full XML parser is not among the dependencies and the property
//! needed is narrow: a malformed or NaN-carrying panel must be caught before it reaches HTML.

/// Checks that `svg` is a single, balanced `<svg>…</svg>` element whose text contains no
/// `NaN`/`inf` token. Returns a description of the first problem found.
pub fn check_svg(svg: &str) -> Result<(), String> {
    let bytes = svg.as_bytes();
    let mut stack: Vec<&str> = Vec::new();
    let mut roots = 0usize;
    let mut i = 0usize;
    while i < bytes.len() {
        if bytes[i] != b'<' {
            if stack.is_empty() && !bytes[i].is_ascii_whitespace() {
                return Err(format!("text outside the root element at byte {i}"));
            }
            i += 1;
            continue;
        }
        let rest = &svg[i..];
        if let Some(body) = rest.strip_prefix("<!--") {
            let end = body.find("-->").ok_or("unterminated comment")?;
            i += 4 + end + 3;
            continue;
        }
        if rest.starts_with("<?") {
            let end = rest
                .find("?>")
                .ok_or("unterminated processing instruction")?;
            i += end + 2;
            continue;
        }
        let end = tag_end(rest).ok_or_else(|| format!("unterminated tag at byte {i}"))?;
        let tag = &rest[1..end];
        i += end + 1;
        if let Some(name) = tag.strip_prefix('/') {
            let name = name.trim();
            match stack.pop() {
                Some(open) if open == name => {}
                Some(open) => return Err(format!("</{name}> closes <{open}>")),
                None => return Err(format!("</{name}> without an open tag")),
            }
            continue;
        }
        let name = tag
            .split(|c: char| c.is_whitespace() || c == '/')
            .next()
            .unwrap_or("");
        if name.is_empty() {
            return Err(format!("empty tag name before byte {i}"));
        }
        if stack.is_empty() {
            roots += 1;
            if name != "svg" {
                return Err(format!("root element is <{name}>, expected <svg>"));
            }
            if roots > 1 {
                return Err("more than one root element".to_string());
            }
        }
        if !tag.ends_with('/') {
            stack.push(name);
        }
    }
    if let Some(open) = stack.last() {
        return Err(format!("<{open}> is never closed"));
    }
    if roots == 0 {
        return Err("no <svg> element".to_string());
    }
    for bad in ["NaN", "inf\"", "inf ", "inf,", "Infinity"] {
        if svg.contains(bad) {
            return Err(format!("contains non-finite token {bad:?}"));
        }
    }
    Ok(())
}

/// Index of the `>` closing the tag that starts at `s[0] == '<'`, skipping quoted attributes.
fn tag_end(s: &str) -> Option<usize> {
    let mut quote: Option<char> = None;
    for (k, c) in s.char_indices().skip(1) {
        match (quote, c) {
            (Some(q), c) if c == q => quote = None,
            (Some(_), _) => {}
            (None, '"' | '\'') => quote = Some(c),
            (None, '>') => return Some(k),
            (None, '<') => return None,
            _ => {}
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::check_svg;

    #[test]
    fn accepts_balanced_svg() {
        let ok =
            r#"<?xml version="1.0"?><svg a="1>2"><g><rect/></g><!-- x --><text>a</text></svg>"#;
        assert_eq!(check_svg(ok), Ok(()));
    }

    #[test]
    fn rejects_broken_svg() {
        assert!(check_svg("<svg><g></svg>").is_err());
        assert!(check_svg("<svg></svg><svg></svg>").is_err());
        assert!(check_svg("<div></div>").is_err());
        assert!(check_svg("<svg><rect x=\"NaN\"/></svg>").is_err());
        assert!(check_svg("<svg><rect x=\"inf\"/></svg>").is_err());
        assert!(check_svg("<svg>").is_err());
        assert!(check_svg("").is_err());
    }
}
