//! Getting things in and out of the app: the page's link, saving a file (a
//! download on the web, a file in the working directory natively), opening one (a
//! file picker on the web; dropping works on both), and the scene as PNG.

use eframe::egui;

/// A file the user opened (picked or dropped): its name and text.
#[derive(Clone, Debug, PartialEq)]
pub struct OpenedFile {
    pub name: String,
    pub text: Result<String, String>,
}

/// Files dropped on the window this frame (natively; on the web they are read
/// asynchronously and arrive through [`picked`]).
pub fn dropped(ctx: &egui::Context) -> Vec<OpenedFile> {
    let files: Vec<_> = ctx.input(|i| i.raw.dropped_files.clone());
    files.into_iter().filter_map(|f| platform::read_dropped(ctx, f)).collect()
}

fn file_name(path: &std::path::Path) -> String {
    match path.file_name() {
        Some(n) => n.to_string_lossy().into_owned(),
        None if path.as_os_str().is_empty() => "dropped file".to_string(),
        None => path.display().to_string(),
    }
}

fn utf8(bytes: Vec<u8>) -> Result<String, String> {
    String::from_utf8(bytes).map_err(|_| "is not UTF-8 text".to_string())
}

/// Crops a screenshot to `rect` (in points) and encodes it as PNG.
pub fn png(image: &egui::ColorImage, rect: egui::Rect, pixels_per_point: f32) -> Result<Vec<u8>, String> {
    let [w, h] = image.size;
    let clamp = |v: f32, hi: usize| ((v * pixels_per_point).round().max(0.0) as usize).min(hi);
    let (x0, y0, x1, y1) = (clamp(rect.min.x, w), clamp(rect.min.y, h), clamp(rect.max.x, w), clamp(rect.max.y, h));
    if x1 <= x0 || y1 <= y0 {
        return Err("the scene is empty".to_string());
    }
    let mut rgba = Vec::with_capacity((x1 - x0) * (y1 - y0) * 4);
    for y in y0..y1 {
        for p in &image.pixels[y * w + x0..y * w + x1] {
            // Screenshots are opaque; drop the alpha that blending left.
            rgba.extend_from_slice(&[p.r(), p.g(), p.b(), 255]);
        }
    }
    encode_png(x1 - x0, y1 - y0, &rgba, &[])
}

/// RGBA rows (top first) as PNG, with `(keyword, text)` chunks.
pub fn encode_png(w: usize, h: usize, rgba: &[u8], texts: &[(&str, &str)]) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, w as u32, h as u32);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    for (k, v) in texts {
        encoder.add_text_chunk(k.to_string(), v.to_string()).map_err(|e| e.to_string())?;
    }
    let mut writer = encoder.write_header().map_err(|e| e.to_string())?;
    writer.write_image_data(rgba).map_err(|e| e.to_string())?;
    writer.finish().map_err(|e| e.to_string())?;
    Ok(out)
}

#[cfg(target_arch = "wasm32")]
mod platform {
    use std::cell::RefCell;

    use eframe::egui;
    use eframe::wasm_bindgen::{JsCast, JsValue, closure::Closure};

    use super::OpenedFile;

    thread_local! {
        static PICKED: RefCell<Vec<OpenedFile>> = const { RefCell::new(Vec::new()) };
    }

    fn js_error(e: JsValue) -> String {
        e.as_string().unwrap_or_else(|| format!("{e:?}"))
    }

    /// The page's query string (without `?`).
    pub fn page_query() -> Option<String> {
        let s = web_sys::window()?.location().search().ok()?;
        let s = s.strip_prefix('?').unwrap_or(&s).to_string();
        (!s.is_empty()).then_some(s)
    }

    /// Whether the page's main pointer is a finger (CSS `pointer: coarse`).
    pub fn coarse_pointer() -> bool {
        web_sys::window().and_then(|w| w.match_media("(pointer: coarse)").ok().flatten()).is_some_and(|m| m.matches())
    }

    /// Says `text` to screen readers: the page's `aria-live` region (index.html).
    pub fn announce(text: &str) {
        let region = web_sys::window().and_then(|w| w.document()).and_then(|d| d.get_element_by_id("sleigh-live"));
        if let Some(region) = region {
            region.set_text_content(Some(text));
        }
    }

    /// The page's address with this query; the address bar is updated to it.
    pub fn page_link(query: &str) -> String {
        let Some(window) = web_sys::window() else { return format!("?{query}") };
        let loc = window.location();
        let base = format!("{}{}", loc.origin().unwrap_or_default(), loc.pathname().unwrap_or_default());
        let link = format!("{base}?{query}");
        if let Ok(history) = window.history() {
            let _ = history.replace_state_with_url(&JsValue::NULL, "", Some(&link));
        }
        link
    }

    /// Starts a download of `bytes` as `name`.
    pub fn save(name: &str, mime: &str, bytes: &[u8]) -> Result<String, String> {
        let document = web_sys::window().and_then(|w| w.document()).ok_or("no document")?;
        let parts = js_sys::Array::new();
        parts.push(&js_sys::Uint8Array::from(bytes));
        let options = web_sys::BlobPropertyBag::new();
        options.set_type(mime);
        let blob = web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &options).map_err(js_error)?;
        let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(js_error)?;
        let a: web_sys::HtmlAnchorElement = document.create_element("a").map_err(js_error)?.unchecked_into();
        a.set_href(&url);
        a.set_download(name);
        a.click();
        let _ = web_sys::Url::revoke_object_url(&url);
        Ok(format!("downloaded {name}"))
    }

    /// Opens the browser's file picker; the file's text arrives through [`picked`].
    pub fn pick(ctx: &egui::Context) {
        let Some(document) = web_sys::window().and_then(|w| w.document()) else { return };
        let Ok(input) = document.create_element("input") else { return };
        let input: web_sys::HtmlInputElement = input.unchecked_into();
        input.set_type("file");
        input.set_accept(".json,application/json");
        let ctx = ctx.clone();
        let reader = input.clone();
        let on_change = Closure::once_into_js(move || {
            let Some(file) = reader.files().and_then(|f| f.get(0)) else { return };
            let name = file.name();
            wasm_bindgen_futures::spawn_local(async move {
                let text = wasm_bindgen_futures::JsFuture::from(file.text())
                    .await
                    .map_err(js_error)
                    .and_then(|v| v.as_string().ok_or_else(|| "is not text".to_string()));
                PICKED.with(|p| p.borrow_mut().push(OpenedFile { name, text }));
                ctx.request_repaint();
            });
        });
        input.set_onchange(Some(on_change.unchecked_ref()));
        input.click();
    }

    /// Reads a dropped file in the background; it arrives through [`picked`].
    pub fn read_dropped(ctx: &egui::Context, f: egui::DroppedFileHandle) -> Option<OpenedFile> {
        let ctx = ctx.clone();
        wasm_bindgen_futures::spawn_local(async move {
            let name = super::file_name(f.path());
            let text = f.bytes_async().await.and_then(super::utf8);
            PICKED.with(|p| p.borrow_mut().push(OpenedFile { name, text }));
            ctx.request_repaint();
        });
        None
    }

    /// Files the picker delivered since the last call.
    pub fn picked() -> Vec<OpenedFile> {
        PICKED.with(|p| std::mem::take(&mut *p.borrow_mut()))
    }
}

#[cfg(not(target_arch = "wasm32"))]
mod platform {
    use eframe::egui;

    use super::OpenedFile;

    pub fn page_query() -> Option<String> {
        None
    }

    /// Natively a touch is seen when it happens (egui's input).
    pub fn coarse_pointer() -> bool {
        false
    }

    /// Natively there is no live region (the window's AccessKit tree has the widgets).
    pub fn announce(_text: &str) {}

    /// Natively there is no page: the link is its query, to paste after the
    /// page's address (or to give to `chaplygin-sleigh --link`).
    pub fn page_link(query: &str) -> String {
        format!("?{query}")
    }

    /// Writes the file in the working directory.
    pub fn save(name: &str, _mime: &str, bytes: &[u8]) -> Result<String, String> {
        let path = std::env::current_dir().map_err(|e| e.to_string())?.join(name);
        std::fs::write(&path, bytes).map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(format!("saved {}", path.display()))
    }

    pub fn read_dropped(_ctx: &egui::Context, f: egui::DroppedFileHandle) -> Option<OpenedFile> {
        Some(OpenedFile { name: super::file_name(f.path()), text: f.bytes().and_then(super::utf8) })
    }

    /// No picker natively: files are dropped on the window or given on the
    /// command line.
    pub fn pick(_ctx: &egui::Context) {}

    pub fn picked() -> Vec<OpenedFile> {
        Vec::new()
    }
}

pub use platform::{announce, coarse_pointer, page_link, page_query, pick, picked, save};

/// Whether this platform has a file picker (else: drop a file on the window).
pub const HAS_PICKER: bool = cfg!(target_arch = "wasm32");

/// Fills the screen: the page's element through the Fullscreen API on the web,
/// the window natively.
pub fn fullscreen(ctx: &egui::Context) -> Result<(), String> {
    #[cfg(target_arch = "wasm32")]
    {
        let _ = ctx;
        let element = web_sys::window().and_then(|w| w.document()).and_then(|d| d.document_element());
        let element = element.ok_or("no document to show fullscreen")?;
        element.request_fullscreen().map_err(|e| format!("fullscreen: {e:?}"))
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        ctx.send_viewport_cmd(egui::ViewportCommand::Fullscreen(true));
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn png_crops_to_the_scene_and_decodes() {
        let mut image = egui::ColorImage::filled([40, 30], egui::Color32::from_rgb(1, 2, 3));
        image.pixels[10 * 40 + 20] = egui::Color32::from_rgb(250, 0, 0);
        let rect = egui::Rect::from_min_max(egui::pos2(5.0, 2.5), egui::pos2(15.0, 10.0));
        let bytes = png(&image, rect, 2.0).unwrap();
        let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (20, 15));
        // Pixel (20, 10) of the screenshot is (10, 5) of the crop.
        assert_eq!(&buf[(5 * 20 + 10) * 4..][..4], &[250, 0, 0, 255]);
        assert_eq!(&buf[..4], &[1, 2, 3, 255]);
        assert!(png(&image, egui::Rect::from_min_max(egui::pos2(50.0, 0.0), egui::pos2(60.0, 5.0)), 1.0).is_err());
    }
}
