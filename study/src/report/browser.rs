//! A headless Chromium, when the machine has one: the screenshot of `report.html`'s
//! first screen that the pipeline writes beside it (`report.png`), and the page's DOM
//! after its scripts ran (what the report test reads its checks from).

use std::path::{Path, PathBuf};
use std::process::Command;

/// The first Chromium-family browser on PATH.
pub fn chromium() -> Option<PathBuf> {
    [
        "chromium",
        "chromium-browser",
        "google-chrome",
        "google-chrome-stable",
    ]
    .iter()
    .find_map(|name| {
        std::env::var_os("PATH").and_then(|paths| {
            std::env::split_paths(&paths)
                .map(|d| d.join(name))
                .find(|p| p.is_file())
        })
    })
}

/// A headless run on `page` (a local file) with `args`; stdout and stderr.
pub fn headless(browser: &Path, page: &Path, args: &[&str]) -> std::io::Result<(String, String)> {
    let page = page.canonicalize()?;
    let profile = std::env::temp_dir().join(format!("anfis-chromium-{}", std::process::id()));
    let o = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
            "--no-first-run",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(args)
        .arg(format!("file://{}", page.display()))
        .output()?;
    let _ = std::fs::remove_dir_all(&profile);
    Ok((
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    ))
}

/// Writes a 1200 × 900 screenshot of `page` to `png`; `Ok(false)` without a browser.
pub fn screenshot(page: &Path, png: &Path) -> std::io::Result<bool> {
    let Some(b) = chromium() else {
        return Ok(false);
    };
    let dir = png.parent().unwrap_or(Path::new("."));
    // Chromium picks the image format by the extension.
    let tmp = dir.join(".report.tmp.png");
    headless(
        &b,
        page,
        &[
            "--window-size=1200,900",
            &format!("--screenshot={}", tmp.display()),
        ],
    )?;
    if !tmp.is_file() {
        return Err(std::io::Error::other("the browser wrote no screenshot"));
    }
    std::fs::rename(&tmp, png)?;
    Ok(true)
}

/// `report.png` beside `out_dir/report.html`; what to tell the user when it could not be
/// written (no browser, or the browser failed), `None` when it was.
pub fn report_png(out_dir: &Path) -> Option<String> {
    match screenshot(&out_dir.join("report.html"), &out_dir.join("report.png")) {
        Ok(true) => None,
        Ok(false) => Some("no Chromium found; report.png not written".into()),
        Err(e) => Some(format!("report.png not written: {e}")),
    }
}
