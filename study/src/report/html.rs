//! `report.html`: the report's Markdown as one self-contained page — every plot inline
//! (SVG as markup, PNG as a data: URI), no script, no network, styled for a phone's width
//! too. Raw HTML in the Markdown (a model or input name can be anything a file says) is
//! written as text.

use base64::Engine as _;
use pulldown_cmark::{html, Event, Options, Parser, Tag};

/// The page for `markdown`, whose images `plots/NAME.svg|png` are replaced by `plots`'
/// contents (file name, bytes).
pub fn page(title: &str, markdown: &str, plots: &[(String, Vec<u8>)]) -> String {
    let events = Parser::new_ext(markdown, Options::ENABLE_TABLES).map(|e| match e {
        // Names from user files reach the Markdown: never let them become markup.
        Event::Html(t) | Event::InlineHtml(t) => Event::Text(t),
        Event::Start(Tag::Image { dest_url, .. }) => {
            let name = dest_url.trim_start_matches("plots/");
            match plots.iter().find(|(n, _)| n == name) {
                Some((n, bytes)) => Event::InlineHtml(figure(n, bytes).into()),
                None => Event::Text(format!("[missing plot {dest_url}]").into()),
            }
        }
        other => other,
    });
    // An image's alt text arrives as Text events until its End: drop them with the tag.
    let mut in_image = 0usize;
    let events = events.filter(|e| match e {
        Event::InlineHtml(t) if t.starts_with("<figure") => {
            in_image += 1;
            true
        }
        Event::End(pulldown_cmark::TagEnd::Image) => {
            in_image = in_image.saturating_sub(1);
            false
        }
        Event::Text(_) => in_image == 0,
        _ => true,
    });
    let mut body = String::new();
    html::push_html(&mut body, events);
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>{}</title>\n<style>\n{STYLE}</style>\n</head>\n<body>\n<main>\n{body}</main>\n</body>\n</html>\n",
        escape(title)
    )
}

/// A figure: an SVG file's markup inline (plotters writes no ids, so several can share a
/// page), any other image as a PNG data: URI named by its file.
fn figure(name: &str, bytes: &[u8]) -> String {
    if name.ends_with(".svg") {
        let svg = String::from_utf8_lossy(bytes);
        return format!("<figure class=\"plot\">{}</figure>", svg.trim_end());
    }
    format!(
        "<figure class=\"plot\"><img alt=\"{}\" src=\"data:image/png;base64,{}\"></figure>",
        escape(name).replace('"', "&quot;"),
        base64::engine::general_purpose::STANDARD.encode(bytes)
    )
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

const STYLE: &str = "body{margin:0;font:15px/1.5 system-ui,-apple-system,'Segoe UI',sans-serif;color:#222;background:#fff}
main{max-width:1100px;margin:0 auto;padding:12px 16px}
h1,h2,h3{line-height:1.25}
table{border-collapse:collapse;display:block;overflow-x:auto;max-width:100%;margin:8px 0}
th,td{border:1px solid #ccc;padding:3px 7px;text-align:left;vertical-align:top}
th{background:#f4f4f4}
code{background:#f4f4f4;padding:0 3px;border-radius:3px}
figure.plot{margin:10px 0;overflow-x:auto}
figure.plot svg,figure.plot img{max-width:100%;height:auto;display:block}
";
