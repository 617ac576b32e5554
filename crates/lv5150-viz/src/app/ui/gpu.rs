//! egui on wgpu, shared by the window and the browser integrations: the 3D view's texture
//! as egui shows it, egui's own textures, and egui's render pass.

use crate::context::RenderContext;

/// The 3D view's texture as egui knows it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewTexture {
    /// egui's id of the texture.
    pub id: egui::TextureId,
    /// Its size in pixels.
    pub size_px: [u32; 2],
}

/// Colour format of the 3D view's texture: what egui samples (gamma-encoded bytes; the
/// renderer encodes sRGB itself).
pub const VIEW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// Makes `view` a texture of `size_px` that egui can show (reusing its egui id when there was
/// one), unless it already is. Shared by the window and the browser integrations.
pub fn ensure_view_texture(
    device: &wgpu::Device,
    egui_renderer: &mut egui_wgpu::Renderer,
    view: &mut Option<(wgpu::Texture, ViewTexture)>,
    size_px: [u32; 2],
) {
    if view.as_ref().is_some_and(|(_, v)| v.size_px == size_px) {
        return;
    }
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("3D view"),
        size: wgpu::Extent3d {
            width: size_px[0],
            height: size_px[1],
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: VIEW_FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    });
    let texture_view = texture.create_view(&wgpu::TextureViewDescriptor::default());
    let id = match view.as_ref() {
        Some((_, old)) => {
            egui_renderer.update_egui_texture_from_wgpu_texture(
                device,
                &texture_view,
                wgpu::FilterMode::Linear,
                old.id,
            );
            old.id
        }
        None => {
            egui_renderer.register_native_texture(device, &texture_view, wgpu::FilterMode::Linear)
        }
    };
    *view = Some((texture, ViewTexture { id, size_px }));
}

/// Applies egui's new and changed textures to `egui_renderer` now (whatever happens to the
/// frame later) and returns the ids to free once the frame is submitted.
pub fn apply_texture_deltas(
    context: &RenderContext,
    egui_renderer: &mut egui_wgpu::Renderer,
    textures_delta: &mut egui::TexturesDelta,
) -> Vec<egui::TextureId> {
    for (id, deltas) in &textures_delta.set {
        for delta in deltas {
            egui_renderer.update_texture(context.device(), context.queue(), *id, delta);
        }
    }
    let free = std::mem::take(&mut textures_delta.free)
        .into_iter()
        .collect();
    textures_delta.clear();
    free
}

/// Tessellates egui's output and records its pass onto `target` (cleared to white) in
/// `encoder`; returns the command buffers egui's callbacks made, to submit before `encoder`.
/// Shared by the window and the browser integrations.
#[allow(clippy::too_many_arguments, reason = "the pieces of one egui frame")]
pub fn encode_egui(
    context: &RenderContext,
    egui_ctx: &egui::Context,
    egui_renderer: &mut egui_wgpu::Renderer,
    encoder: &mut wgpu::CommandEncoder,
    shapes: Vec<egui::epaint::ClippedShape>,
    pixels_per_point: f32,
    size_in_pixels: [u32; 2],
    target: &wgpu::TextureView,
) -> Vec<wgpu::CommandBuffer> {
    let paint_jobs = egui_ctx.tessellate(shapes, pixels_per_point);
    let screen = egui_wgpu::ScreenDescriptor {
        size_in_pixels,
        pixels_per_point,
    };
    let user_buffers = egui_renderer.update_buffers(
        context.device(),
        context.queue(),
        encoder,
        &paint_jobs,
        &screen,
    );
    let mut pass = encoder
        .begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("egui"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: target,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::WHITE),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        })
        .forget_lifetime();
    egui_renderer.render(&mut pass, &paint_jobs, &screen);
    user_buffers
}
