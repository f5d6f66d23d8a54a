//! What the app needs of its platform, the page or the native window: files
//! (open, save, downloads), the page's link and clipboard, fonts, the page's own
//! HTML controls, the narration's live region, and the browser tests' hook.

pub mod files;
pub mod fonts;
pub mod narrate;
pub mod page_controls;
#[cfg(target_arch = "wasm32")]
pub mod pool;
pub mod share;
pub mod test_hook;
