// Camera shared by the scene's pipelines. World units -> pixels of the scene rect.
struct Camera {
    // World point at the centre of the view (relative to the trail origin).
    center: vec2<f32>,
    // Pixels per world unit.
    scale: f32,
    // Simulated time now (trail fading).
    t_now: f32,
    // Size of the scene rect in physical pixels.
    viewport: vec2<f32>,
    // Simulated seconds over which the trail fades out.
    fade: f32,
    // Grid spacing in world units (minor lines; major every 5).
    grid: f32,
};

@group(0) @binding(0) var<uniform> cam: Camera;

fn world_to_px(w: vec2<f32>) -> vec2<f32> {
    let d = (w - cam.center) * cam.scale;
    return vec2<f32>(d.x, -d.y) + 0.5 * cam.viewport;
}

fn px_to_clip(px: vec2<f32>) -> vec4<f32> {
    let ndc = px / cam.viewport * 2.0 - vec2<f32>(1.0, 1.0);
    return vec4<f32>(ndc.x, -ndc.y, 0.0, 1.0);
}

// Corner k (0..5) of a quad as two triangles, in [-1, 1]^2.
fn quad_corner(k: u32) -> vec2<f32> {
    var c = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(-1.0, 1.0),
    );
    return c[k];
}

// Distance from p to the segment a-b.
fn segment_distance(p: vec2<f32>, a: vec2<f32>, b: vec2<f32>) -> f32 {
    let ab = b - a;
    let h = clamp(dot(p - a, ab) / max(dot(ab, ab), 1e-12), 0.0, 1.0);
    return length(p - a - ab * h);
}
