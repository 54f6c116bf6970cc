//! The page: one HTML file holding its style, its data (JSON), three.js and the script that
//! draws the data, all inline, so it opens from disk with no server and no network.

use serde::Serialize;

/// three.js, vendored (r169, MIT: `crates/cli/vendor/three/LICENSE`), as its ES module.
const THREE_JS: &str = include_str!("../../vendor/three/three.module.min.js");
/// three.js' orbit controls (same release and licence), importing `three`.
const ORBIT_JS: &str = include_str!("../../vendor/three/OrbitControls.js");
const APP_JS: &str = include_str!("assets/report.js");
const STYLE_CSS: &str = include_str!("assets/report.css");

/// Console errors, failed promises and script errors, kept for anyone who asks (the browser
/// tests read `window.cuffErrors`), before any other script runs.
const ERROR_TRAP_JS: &str = "window.cuffErrors=[];\
addEventListener('error',e=>cuffErrors.push(String(e.message||e)));\
addEventListener('unhandledrejection',e=>cuffErrors.push(String(e.reason)));\
{const f=console.error;console.error=(...a)=>{cuffErrors.push(a.map(String).join(' '));f(...a)}}";

/// JSON safe inside a `<script>` element: `</` written `<\/` (the same string to JSON).
fn script_json(data: &impl Serialize) -> serde_json::Result<String> {
    Ok(serde_json::to_string(data)?.replace("</", "<\\/"))
}

/// `text` safe as HTML text.
fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// The page titled `title` (its header names `what`), drawing `data`, whose `kind` field
/// (`run`, `optimise`, `population`, `studio`) picks the layout.
pub(crate) fn page(title: &str, what: &str, data: &impl Serialize) -> serde_json::Result<String> {
    let json = script_json(data)?;
    let mut s = String::with_capacity(THREE_JS.len() + ORBIT_JS.len() + json.len() + 64 * 1024);
    s.push_str("<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n");
    s.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
    s.push_str(&format!("<title>{}</title>\n", escape(title)));
    s.push_str(&format!("<script>{ERROR_TRAP_JS}</script>\n"));
    s.push_str(&format!("<style>\n{STYLE_CSS}</style></head>\n<body>\n"));
    s.push_str(&format!(
        "<header><h1>{}</h1><div class=\"sub\">{}; pressures in kPa and mmHg (1 kPa = 7.5 mmHg)</div></header>\n",
        escape(title),
        escape(what)
    ));
    s.push_str("<main id=\"app\"></main>\n");
    s.push_str("<footer>Made by cuff. 3-D view: three.js r169 (MIT licence, inlined).</footer>\n");
    s.push_str(&format!(
        "<script type=\"application/json\" id=\"cuff-data\">{json}</script>\n"
    ));
    s.push_str(&format!(
        "<script type=\"text/plain\" id=\"three-src\">{THREE_JS}</script>\n"
    ));
    s.push_str(&format!(
        "<script type=\"text/plain\" id=\"orbit-src\">{ORBIT_JS}</script>\n"
    ));
    s.push_str(&format!("<script type=\"module\">\n{APP_JS}</script>\n"));
    s.push_str("</body></html>\n");
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_inlined_script_closes_its_element_early() {
        for (name, text) in [
            ("three", THREE_JS),
            ("orbit", ORBIT_JS),
            ("app", APP_JS),
            ("trap", ERROR_TRAP_JS),
        ] {
            assert!(
                !text.to_ascii_lowercase().contains("</script"),
                "{name} holds </script"
            );
        }
    }

    #[test]
    fn json_in_a_script_cannot_close_it_and_reads_back_the_same() {
        let data = serde_json::json!({ "name": "a</script><b>" });
        let s = script_json(&data).expect("serialises");
        assert!(!s.contains("</"));
        let back: serde_json::Value = serde_json::from_str(&s).expect("still JSON");
        assert_eq!(back, data);
    }

    #[test]
    fn the_page_names_its_title_escaped_and_holds_the_data() {
        let p = page("a <b> & c", "run", &serde_json::json!({"kind": "run"})).expect("page");
        assert!(p.contains("<title>a &lt;b&gt; &amp; c</title>"));
        assert!(p.contains(r#"{"kind":"run"}"#));
        assert!(p.starts_with("<!doctype html>"));
    }
}
