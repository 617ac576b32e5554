//! The crate's one error type.

/// Everything that can go wrong while setting up the GPU, building meshes or rendering.
///
/// ```
/// use lv5150_viz::{Mesh, VizError};
///
/// let err = Mesh::new(vec![[0.0; 3]], vec![], vec![]).unwrap_err();
/// assert!(matches!(err, VizError::InvalidMesh { .. }));
/// ```
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum VizError {
    /// No graphics adapter could be found (no GPU and no software driver).
    #[error(
        "no graphics adapter found ({source}). Without a GPU, install Mesa's software Vulkan \
         driver (lavapipe): run `scripts/install-system-deps` as root, or \
         `apt-get install mesa-vulkan-drivers libvulkan1`"
    )]
    NoAdapter {
        /// What wgpu reported for each backend.
        #[source]
        source: wgpu::RequestAdapterError,
    },

    /// The adapter was found but refused to open a device.
    #[error("the graphics adapter `{adapter}` refused to open a device: {source}")]
    RequestDevice {
        /// Name and backend of the adapter.
        adapter: String,
        /// What wgpu reported.
        #[source]
        source: wgpu::RequestDeviceError,
    },

    /// The requested image or viewport size cannot be drawn on this device.
    #[error("cannot draw a {width}x{height} px image: each side must be between 1 and {max_px} px")]
    InvalidImageSize {
        /// Requested width in pixels.
        width: u32,
        /// Requested height in pixels.
        height: u32,
        /// The device's largest texture side in pixels.
        max_px: u32,
    },

    /// Mesh data is inconsistent (lengths, indices, non-finite values, sizes).
    #[error("invalid mesh: {reason}")]
    InvalidMesh {
        /// What is wrong with it.
        reason: String,
    },

    /// The GPU (or wgpu's validation) reported an error while doing something.
    #[error("the GPU reported an error while {during}: {message}")]
    Gpu {
        /// What the renderer was doing.
        during: &'static str,
        /// wgpu's message.
        message: String,
    },

    /// Waiting for the GPU to finish failed.
    #[error("waiting for the GPU failed: {0}")]
    Poll(#[from] wgpu::PollError),

    /// Mapping the read-back buffer failed.
    #[error("reading the rendered image back from the GPU failed: {0}")]
    Readback(#[from] wgpu::BufferAsyncError),

    /// The mapped read-back buffer could not be viewed.
    #[error("reading the rendered image back from the GPU failed: {0}")]
    ReadbackView(#[from] wgpu::MapRangeError),

    /// The read-back finished without the buffer being mapped (the device was lost).
    #[error("the GPU finished without delivering the rendered image (device lost?)")]
    ReadbackIncomplete,
}
