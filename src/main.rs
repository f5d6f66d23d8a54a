//! The sleigh in a native window: the same app as the web page.

fn main() -> eframe::Result {
    env_logger::init();
    let options = eframe::NativeOptions {
        viewport: eframe::egui::ViewportBuilder::default()
            .with_title("Chaplygin sleigh")
            .with_inner_size([1280.0, 800.0]),
        ..Default::default()
    };
    eframe::run_native(
        "chaplygin-sleigh",
        options,
        Box::new(|cc| Ok(Box::new(chaplygin_sleigh::app::SleighApp::new(cc)))),
    )
}
