//! The configuration a link carries, from the page's query string.
//!
//! ```
//! use lv5150_viz::web::config::{Backend, WebConfig};
//!
//! let c = WebConfig::from_query("?joints_deg=45,24,-128,104,0&backend=webgl");
//! assert_eq!(c.backend, Backend::WebGl);
//! assert_eq!(c.joints_deg, Some([45.0, 24.0, -128.0, 104.0, 0.0]));
//! assert!(c.problems.is_empty());
//!
//! let bad = WebConfig::from_query("?target=1,2,oops&view=sideways");
//! assert!(bad.target.is_none());
//! assert_eq!(bad.problems.len(), 2);
//! ```

use crate::app::args::{parse_list, parse_view};
use crate::camera::ViewPreset;

/// Which graphics API the page asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Backend {
    /// WebGPU where the browser has it, else WebGL2.
    #[default]
    Auto,
    /// WebGL2 even where WebGPU exists (`?backend=webgl`).
    WebGl,
}

/// What the query string asked for; `problems` explains every parameter that was ignored.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WebConfig {
    /// `backend=webgl` (or `webgl2`, `gl`) forces the fallback; `webgpu`/`auto` is the default.
    pub backend: Backend,
    /// `joints_deg=a,b,c,d,e`: the arm's joints in FK mode.
    pub joints_deg: Option<[f64; 5]>,
    /// `target=x,y,z,pitch,roll` (mm, deg): an IK target (IK mode); wins over `joints_deg`
    /// for the mode, the joints stay the configuration the IK starts from.
    pub target: Option<[f64; 5]>,
    /// `gripper_mm=v`: the gripper opening (0 to 50 mm).
    pub gripper_mm: Option<f64>,
    /// `view=front|side|top|iso`.
    pub view: Option<ViewPreset>,
    /// `urdf=PATH`: a robot file on the page's site to open (the page fetches it); the pose
    /// the link gives (`joints_deg`, `target`) is for that robot, applied once it is open.
    pub urdf: Option<String>,
    /// One sentence per parameter that could not be used.
    pub problems: Vec<String>,
}

/// Longest query string looked at; the rest is ignored (a link is not a file).
const MAX_QUERY_BYTES: usize = 4096;

impl WebConfig {
    /// Parses `location.search` (with or without the leading `?`). Unknown parameters are
    /// ignored; malformed ones are listed in [`WebConfig::problems`].
    #[must_use]
    pub fn from_query(query: &str) -> Self {
        let mut config = Self::default();
        let mut query = query.strip_prefix('?').unwrap_or(query);
        if query.len() > MAX_QUERY_BYTES {
            let mut end = MAX_QUERY_BYTES;
            while !query.is_char_boundary(end) {
                end -= 1;
            }
            query = &query[..end];
            config.problems.push(format!(
                "the link is longer than {MAX_QUERY_BYTES} bytes: the rest is ignored"
            ));
        }
        for pair in query.split('&').filter(|p| !p.is_empty()) {
            let (key, value) = pair.split_once('=').unwrap_or((pair, ""));
            let key = percent_decode(key);
            let value = percent_decode(value);
            match key.as_str() {
                "backend" => match value.to_ascii_lowercase().as_str() {
                    "webgl" | "webgl2" | "gl" => config.backend = Backend::WebGl,
                    "webgpu" | "auto" | "" => config.backend = Backend::Auto,
                    other => config
                        .problems
                        .push(format!("backend `{other}`: expected webgl or webgpu")),
                },
                "joints_deg" => match parse_list::<5>("joints_deg", &value) {
                    Ok(v) => config.joints_deg = Some(v),
                    Err(e) => config.problems.push(e.to_string()),
                },
                "target" => match parse_list::<5>("target", &value) {
                    Ok(v) => config.target = Some(v),
                    Err(e) => config.problems.push(e.to_string()),
                },
                "gripper_mm" => match parse_list::<1>("gripper_mm", &value) {
                    Ok([v]) if (0.0..=50.0).contains(&v) => config.gripper_mm = Some(v),
                    Ok(_) => config
                        .problems
                        .push(format!("gripper_mm `{value}`: expected 0 to 50")),
                    Err(e) => config.problems.push(e.to_string()),
                },
                // Named as the link names it (the command line's option is `--view`).
                "view" => match parse_view(&value) {
                    Ok(v) => config.view = Some(v),
                    Err(_) => config
                        .problems
                        .push(format!("view `{value}`: expected front, side, top or iso")),
                },
                "urdf" if !value.is_empty() => config.urdf = Some(value),
                _ => {}
            }
        }
        config
    }
}

/// `application/x-www-form-urlencoded` decoding: `+` is a space, `%XX` a byte; a malformed
/// escape stays as written, invalid UTF-8 becomes U+FFFD.
fn percent_decode(text: &str) -> String {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'+' => out.push(b' '),
            b'%' => {
                let hex = bytes
                    .get(i + 1..i + 3)
                    .and_then(|h| std::str::from_utf8(h).ok())
                    .and_then(|h| u8::from_str_radix(h, 16).ok());
                if let Some(b) = hex {
                    out.push(b);
                    i += 3;
                    continue;
                }
                out.push(b'%');
            }
            b => out.push(b),
        }
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_link_carries_joints_target_and_backend() {
        let c = WebConfig::from_query("?target=250%2C40%2C100%2C-60%2C15&view=top&gripper_mm=0");
        assert_eq!(c.target, Some([250.0, 40.0, 100.0, -60.0, 15.0]));
        assert_eq!(c.view, Some(ViewPreset::Top));
        assert_eq!(c.gripper_mm, Some(0.0));
        assert_eq!(c.backend, Backend::Auto);
        assert!(c.problems.is_empty(), "{:?}", c.problems);
        let c = WebConfig::from_query("?urdf=robots/a%20b.urdf&target=1,2,3,4,5");
        assert_eq!(c.urdf.as_deref(), Some("robots/a b.urdf"));
        assert_eq!(c.target, Some([1.0, 2.0, 3.0, 4.0, 5.0]));
    }

    #[test]
    fn any_input_is_parsed_or_explained_never_a_panic() {
        for q in [
            "",
            "?",
            "&&&",
            "?joints_deg",
            "?joints_deg=1,2,3,4,inf",
            "?joints_deg=%",
            "?joints_deg=%zz",
            "?target=%E2%82",
            "?backend=vulkan",
            "?gripper_mm=-1",
            "?view=",
            "?=&=x",
        ] {
            let c = WebConfig::from_query(q);
            assert!(c.joints_deg.is_none() && c.target.is_none(), "{q}");
        }
        assert_eq!(WebConfig::from_query("?backend=vulkan").problems.len(), 1);
        let long = format!("?x={}é", "a".repeat(MAX_QUERY_BYTES));
        assert_eq!(WebConfig::from_query(&long).problems.len(), 1);
    }

    #[test]
    fn problems_name_the_link_parameter_not_a_command_line_option() {
        let c = WebConfig::from_query("?view=sideways&joints_deg=1,2");
        assert_eq!(c.problems.len(), 2, "{:?}", c.problems);
        assert!(
            c.problems[0].starts_with("view `sideways`"),
            "{:?}",
            c.problems
        );
        assert!(c.problems[1].contains("joints_deg"), "{:?}", c.problems);
        assert!(
            c.problems.iter().all(|p| !p.contains("--")),
            "{:?}",
            c.problems
        );
    }

    #[test]
    fn percent_decoding() {
        assert_eq!(percent_decode("a+b%2C%2d%"), "a b,-%");
        assert_eq!(percent_decode("%C3%A9"), "é");
    }
}
