// The sleigh's shapes as instanced quads shaded by signed distance (anti-aliased
// in pixels): ellipses, capsules (segments with a width) and the background grid.
// Vertex inputs only (no storage buffers), so it runs on WebGL2 too.

struct Shape {
    // kind 0 ellipse fill, 1 ellipse outline: (cx, cy, semi-axis 1, semi-axis 2)
    // kind 2 capsule: (x0, y0, x1, y1)
    // kind 3 grid: unused
    // kind 4 triangle: (x0, y0, x1, y1), corner 2 in extra.xy
    @location(0) geom: vec4<f32>,
    // kind 0/1: (angle of axis 1, outline width px, -, -); kind 2: (width px, -, -, -);
    // kind 3: the background under the grid (rgba, not premultiplied)
    @location(1) extra: vec4<f32>,
    @location(2) color: vec4<f32>,
    @location(3) kind: f32,
};

struct VsOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) px: vec2<f32>,
    @location(1) @interpolate(flat) geom: vec4<f32>,
    @location(2) @interpolate(flat) extra: vec4<f32>,
    @location(3) @interpolate(flat) color: vec4<f32>,
    @location(4) @interpolate(flat) kind: f32,
};

@vertex
fn vs_main(@builtin(vertex_index) vi: u32, s: Shape) -> VsOut {
    let c = quad_corner(vi);
    var px: vec2<f32>;
    if (s.kind < 1.5) {
        let centre = world_to_px(s.geom.xy);
        let r = max(s.geom.z, s.geom.w) * cam.scale + s.extra.y + 2.0;
        px = centre + c * r;
    } else if (s.kind < 2.5) {
        let a = world_to_px(s.geom.xy);
        let b = world_to_px(s.geom.zw);
        let lo = min(a, b) - vec2<f32>(s.extra.x + 2.0);
        let hi = max(a, b) + vec2<f32>(s.extra.x + 2.0);
        px = mix(lo, hi, c * 0.5 + vec2<f32>(0.5));
    } else if (s.kind < 3.5) {
        px = (c * 0.5 + vec2<f32>(0.5)) * cam.viewport;
    } else {
        // A triangle: corners 0, 1, 2, then three copies of corner 2 (nothing drawn).
        var corners = array<vec2<f32>, 3>(s.geom.xy, s.geom.zw, s.extra.xy);
        px = world_to_px(corners[min(vi, 2u)]);
    }
    var out: VsOut;
    out.clip = px_to_clip(px);
    out.px = px;
    out.geom = s.geom;
    out.extra = s.extra;
    out.color = s.color;
    out.kind = s.kind;
    return out;
}

fn coverage(d_px: f32) -> f32 {
    return clamp(0.5 - d_px, 0.0, 1.0);
}

fn grid_line(coord: f32, spacing: f32) -> f32 {
    // Distance in pixels to the nearest line of this spacing.
    let f = coord / spacing;
    return abs(f - round(f)) * spacing * cam.scale;
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4<f32> {
    var a: f32;
    if (in.kind < 1.5) {
        // Ellipse: approximate distance = f / |grad f| with f = |q / axes| - 1.
        let d = vec2<f32>(in.px.x - world_to_px(in.geom.xy).x, world_to_px(in.geom.xy).y - in.px.y) / cam.scale;
        let cs = vec2<f32>(cos(in.extra.x), sin(in.extra.x));
        let q = vec2<f32>(dot(d, cs), dot(d, vec2<f32>(-cs.y, cs.x)));
        let axes = max(in.geom.zw, vec2<f32>(1e-6));
        let k = length(q / axes);
        let grad = length(q / (axes * axes)) / max(k, 1e-6);
        let dist_px = (k - 1.0) / max(grad, 1e-6) * cam.scale;
        if (in.kind < 0.5) {
            a = coverage(dist_px);
        } else {
            a = coverage(abs(dist_px) - 0.5 * in.extra.y);
        }
    } else if (in.kind < 2.5) {
        let dist = segment_distance(in.px, world_to_px(in.geom.xy), world_to_px(in.geom.zw));
        a = coverage(dist - 0.5 * in.extra.x);
    } else if (in.kind > 3.5) {
        a = 1.0;
    } else {
        let w = vec2<f32>(in.px.x - 0.5 * cam.viewport.x, 0.5 * cam.viewport.y - in.px.y) / cam.scale + cam.center + in.geom.xy;
        let minor = min(grid_line(w.x, cam.grid), grid_line(w.y, cam.grid));
        let major = min(grid_line(w.x, 5.0 * cam.grid), grid_line(w.y, 5.0 * cam.grid));
        a = max(0.35 * coverage(minor - 0.5), coverage(major - 0.7));
        // The lines over the background, premultiplied.
        let line = in.color.a * a;
        let under = in.extra.a * (1.0 - line);
        return vec4<f32>(in.color.rgb * line + in.extra.rgb * under, line + under);
    }
    // Premultiplied alpha, as egui blends.
    return vec4<f32>(in.color.rgb * in.color.a * a, in.color.a * a);
}
