//! Composition of standalone panel SVGs into one document (a figure panel made of two stacked
//! charts, as Fig. 4c,d with f and η over the same lengths).

use crate::figures::FigureError;

/// Width and height from the root `<svg …>` tag.
fn root_size(svg: &str) -> Option<(f64, f64)> {
    let start = svg.find("<svg")?;
    let tag = &svg[start..start + svg[start..].find('>')?];
    let attr = |name: &str| -> Option<f64> {
        let key = format!(" {name}=\"");
        let i = tag.find(&key)? + key.len();
        let j = tag[i..].find('"')? + i;
        tag[i..j].trim_end_matches("px").parse().ok()
    };
    Some((attr("width")?, attr("height")?))
}

/// `svgs` stacked top to bottom in one `<svg>` root; each keeps its own coordinates.
pub fn stack_vertical(svgs: &[String]) -> Result<String, FigureError> {
    let mut body = String::new();
    let (mut width, mut y) = (0.0f64, 0.0f64);
    for s in svgs {
        let (w, h) = root_size(s).ok_or(FigureError::InvalidParameter {
            panel: "stack_vertical",
            reason: "a part has no root <svg> with width and height".into(),
        })?;
        let start = s.find("<svg").unwrap_or(0);
        body.push_str(&format!("<svg x=\"0\" y=\"{y}\"{}", &s[start + 4..]));
        body.push('\n');
        width = width.max(w);
        y += h;
    }
    if svgs.is_empty() {
        return Err(FigureError::InvalidParameter {
            panel: "stack_vertical",
            reason: "nothing to stack".into(),
        });
    }
    Ok(format!(
        "<svg width=\"{width}\" height=\"{y}\" viewBox=\"0 0 {width} {y}\" \
         xmlns=\"http://www.w3.org/2000/svg\">\n{body}</svg>\n"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figures::check::check_svg;

    #[test]
    fn stacks_two_parts_into_one_root() {
        let a = r#"<svg width="100" height="50" viewBox="0 0 100 50" xmlns="http://www.w3.org/2000/svg"><rect x="0" y="0" width="10" height="10"/></svg>"#;
        let b = r#"<svg width="120" height="30" xmlns="http://www.w3.org/2000/svg"></svg>"#;
        let s = stack_vertical(&[a.to_string(), b.to_string()]).unwrap();
        check_svg(&s).unwrap();
        assert!(s.starts_with(r#"<svg width="120" height="80""#));
        assert!(s.contains(r#"<svg x="0" y="50" width="120""#));
        assert!(stack_vertical(&[]).is_err());
    }
}
