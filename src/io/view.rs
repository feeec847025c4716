//! The walk viewer page (`walk.html`): one self-contained HTML file, no network. The template
//! (`assets/view/walk.html`) gets the title, the data as JSON (any serialisable value; `crate::studies::view`
//! builds it) and the viewer bundle (`assets/view/viewer.min.js`: `assets/view/src/viewer.js` with the parts
//! of three.js it uses, built by `scripts/build_view.sh`; versions in `assets/view/VERSIONS`, three.js's MIT
//! licence in `assets/view/LICENSE-three.txt`), all inlined.

/// The page template.
pub const TEMPLATE: &str = include_str!("../../assets/view/walk.html");
/// The viewer and three.js, bundled and minified.
pub const VIEWER_JS: &str = include_str!("../../assets/view/viewer.min.js");

fn html_text(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// JSON text of `data` safe inside `<script type="application/json">`: `<`, `>` and `&` (which occur only
/// inside JSON strings) as `\u` escapes, so no `</script>` or `<!--` can end or change the element.
pub fn script_json<T: serde::Serialize>(data: &T) -> Result<String, serde_json::Error> {
    Ok(serde_json::to_string(data)?
        .replace('<', "\\u003c")
        .replace('>', "\\u003e")
        .replace('&', "\\u0026"))
}

/// The page: `title` and `subtitle` as text, `data` for the viewer; `actual_zmp` adds the legend entry of the
/// actual ZMP (dashed red).
pub fn walk_html<T: serde::Serialize>(
    title: &str,
    subtitle: &str,
    data: &T,
    actual_zmp: bool,
) -> Result<String, serde_json::Error> {
    let legend = if actual_zmp {
        "<span><i style=\"background:repeating-linear-gradient(90deg,#d0342c 0 6px,transparent 6px 10px)\"></i>actual ZMP</span>"
    } else {
        ""
    };
    let json = script_json(data)?;
    // the viewer last: its text is not searched for placeholders
    Ok(TEMPLATE
        .replace("{{TITLE}}", &html_text(title))
        .replace("{{SUBTITLE}}", &html_text(subtitle))
        .replace("{{ACTUAL_LEGEND}}", legend)
        .replacen("{{DATA}}", &json, 1)
        .replacen("{{VIEWER}}", VIEWER_JS, 1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bundle_can_be_inlined() {
        assert!(!VIEWER_JS.to_ascii_lowercase().contains("</script"));
        assert!(
            !VIEWER_JS.contains("{{"),
            "no placeholder inside the bundle"
        );
        for p in [
            "{{TITLE}}",
            "{{SUBTITLE}}",
            "{{ACTUAL_LEGEND}}",
            "{{DATA}}",
            "{{VIEWER}}",
        ] {
            assert!(TEMPLATE.contains(p), "{p}");
        }
    }

    #[test]
    fn data_cannot_close_its_script() {
        let page = walk_html(
            "a <b> & c",
            "s",
            &serde_json::json!({"urdf": "</script><!-- x"}),
            true,
        )
        .unwrap();
        let data = page.split("id=\"walk-data\">").nth(1).unwrap();
        let data = data.split("</script>").next().unwrap();
        let back: serde_json::Value = serde_json::from_str(data).unwrap();
        assert_eq!(back["urdf"], "</script><!-- x");
        assert!(page.contains("<title>a &lt;b&gt; &amp; c</title>"));
        assert!(page.contains("actual ZMP"));
        assert!(!page.contains("{{"));
    }
}
