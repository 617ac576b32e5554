//! The browser's console and `Error`, for the modules of the page.

use wasm_bindgen::prelude::*;

#[wasm_bindgen]
extern "C" {
    #[wasm_bindgen(js_namespace = console, js_name = error)]
    pub(super) fn console_error(message: &str);
    #[wasm_bindgen(js_namespace = console, js_name = warn)]
    pub(super) fn console_warn(message: &str);
    #[wasm_bindgen(js_namespace = console, js_name = info)]
    pub(super) fn console_info(message: &str);
}

/// A JS `Error` with `message`.
pub(super) fn js_error(message: impl AsRef<str>) -> JsValue {
    js_sys::Error::new(message.as_ref()).into()
}
