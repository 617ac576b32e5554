//! The GPU connection: instance, adapter, device and queue; the depth format and the MSAA
//! sample count the adapter allows with it.

use std::sync::{Arc, Mutex, PoisonError};

use crate::error::VizError;

/// Depth buffer format of every draw (the renderer's, and what the MSAA count is checked
/// against).
pub(crate) const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// How many uncaptured GPU error messages are kept for [`RenderContext::take_gpu_errors`].
const MAX_KEPT_ERRORS: usize = 16;

/// Owns the wgpu instance, adapter, device and queue.
///
/// Create it headless ([`RenderContext::headless`]) for offscreen images, or with a window's
/// surface ([`RenderContext::new_async`]) for an app. GPU errors outside the renderer's own
/// error scopes are collected (never panicking) and can be read with
/// [`RenderContext::take_gpu_errors`].
#[derive(Debug)]
pub struct RenderContext {
    instance: wgpu::Instance,
    adapter: wgpu::Adapter,
    device: wgpu::Device,
    queue: wgpu::Queue,
    gpu_errors: Arc<Mutex<Vec<String>>>,
}

impl RenderContext {
    /// A context without any window, blocking until the device is ready.
    ///
    /// Backends can be chosen with the `WGPU_BACKEND` environment variable (e.g. `vulkan`,
    /// `gl`), the adapter with `WGPU_ADAPTER_NAME`.
    ///
    /// # Errors
    /// [`VizError::NoAdapter`] when there is no GPU and no software driver,
    /// [`VizError::RequestDevice`] when the adapter refuses to open a device.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn headless() -> Result<Self, VizError> {
        pollster::block_on(Self::headless_async())
    }

    /// [`RenderContext::headless`] as a future, for targets that cannot block.
    ///
    /// # Errors
    /// As [`RenderContext::headless`].
    pub async fn headless_async() -> Result<Self, VizError> {
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        Self::new_async(instance, None).await
    }

    /// A context on an existing instance, with an adapter able to present to
    /// `compatible_surface` if one is given (create the surface from the same instance).
    ///
    /// # Errors
    /// As [`RenderContext::headless`].
    pub async fn new_async(
        instance: wgpu::Instance,
        compatible_surface: Option<&wgpu::Surface<'_>>,
    ) -> Result<Self, VizError> {
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                force_fallback_adapter: false,
                compatible_surface,
                apply_limit_buckets: false,
            })
            .await
            .map_err(|source| VizError::NoAdapter { source })?;
        // WebGL2-level limits run everywhere (browsers included); take the adapter's texture
        // size so large images still work.
        let required_limits =
            wgpu::Limits::downlevel_webgl2_defaults().using_resolution(adapter.limits());
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("lv5150-viz device"),
                required_features: wgpu::Features::empty(),
                required_limits,
                ..Default::default()
            })
            .await
            .map_err(|source| VizError::RequestDevice {
                adapter: describe(&adapter.get_info()),
                source,
            })?;
        let gpu_errors = Arc::new(Mutex::new(Vec::new()));
        let sink = Arc::clone(&gpu_errors);
        device.on_uncaptured_error(Arc::new(move |error: wgpu::Error| {
            let mut kept = sink.lock().unwrap_or_else(PoisonError::into_inner);
            if kept.len() < MAX_KEPT_ERRORS {
                kept.push(error.to_string());
            }
        }));
        Ok(Self {
            instance,
            adapter,
            device,
            queue,
            gpu_errors,
        })
    }

    /// The wgpu instance (create window surfaces from it).
    #[must_use]
    pub fn instance(&self) -> &wgpu::Instance {
        &self.instance
    }

    /// The adapter in use.
    #[must_use]
    pub fn adapter(&self) -> &wgpu::Adapter {
        &self.adapter
    }

    /// The device.
    #[must_use]
    pub fn device(&self) -> &wgpu::Device {
        &self.device
    }

    /// The queue.
    #[must_use]
    pub fn queue(&self) -> &wgpu::Queue {
        &self.queue
    }

    /// The adapter's name, backend and type, e.g. `llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan, Cpu)`.
    #[must_use]
    pub fn adapter_description(&self) -> String {
        describe(&self.adapter.get_info())
    }

    /// The largest image side, in pixels, this device can render.
    #[must_use]
    pub fn max_image_side_px(&self) -> u32 {
        self.device.limits().max_texture_dimension_2d
    }

    /// The MSAA sample count used for a colour format: 4 if the adapter supports it for that
    /// format and the depth buffer, else 1.
    #[must_use]
    pub fn sample_count_for(&self, color_format: wgpu::TextureFormat) -> u32 {
        sample_count_for(&self.adapter, color_format)
    }

    /// GPU errors that happened outside the renderer's error scopes since the last call
    /// (at most 16 are kept).
    #[must_use]
    pub fn take_gpu_errors(&self) -> Vec<String> {
        std::mem::take(
            &mut *self
                .gpu_errors
                .lock()
                .unwrap_or_else(PoisonError::into_inner),
        )
    }
}

fn describe(info: &wgpu::AdapterInfo) -> String {
    format!("{} ({:?}, {:?})", info.name, info.backend, info.device_type)
}

/// 4 if the adapter can multisample `color_format` and the depth format 4×, else 1.
pub(crate) fn sample_count_for(adapter: &wgpu::Adapter, color_format: wgpu::TextureFormat) -> u32 {
    let supports_4x = |format| {
        adapter
            .get_texture_format_features(format)
            .flags
            .sample_count_supported(4)
    };
    if supports_4x(color_format) && supports_4x(DEPTH_FORMAT) {
        4
    } else {
        1
    }
}
