//! `lrc studio`: the demonstrator page's domain logic, as functions from a
//! request to a response, with no HTTP in them.
//!
//! A key design decision is that the server is stateless: the page holds
//! the demonstration being made (its start world and its clicks) and sends
//! it whole with every request, and every answer is computed by the
//! passes the command line uses. A click is checked by writing the
//! demonstration as canonical text ([`crate::demo::text::print`]) and
//! running the ordinary checker ([`crate::demo::check_file`]) on it, so
//! the page's refusal is the message `lrc demos check` prints and a saved
//! file is the bytes `lrc demos fmt` gives; an episode is
//! [`crate::sim::run_decided_observed`] with the controller
//! [`crate::controllers::load_decider`] loads, so the page replays the
//! trace `lrc sim --trace` writes. The HTTP layer (the binary's
//! `studio.rs`) only reads bounded bodies, calls [`handle`] inside a
//! panic guard and writes the answer.
//!
//! Files are read and written only inside the folder the studio serves
//! ([`crate::io::inside`]), and a save over an existing file needs
//! `"overwrite": true` in the request.

mod demonstrate;
mod gait;
mod teach;
mod verify;
mod world;

use std::path::{Path, PathBuf};

use serde::Serialize;
use serde_json::{json, Value};

pub use world::WorldJson;

/// The largest request body the server reads, in bytes; a larger one is
/// refused with 413 before it is parsed.
pub const MAX_BODY: usize = 1 << 20;

/// The page, its script and its style, built into the binary.
const INDEX_HTML: &str = include_str!("assets/index.html");
const STUDIO_JS: &str = include_str!("assets/studio.js");
const STUDIO_CSS: &str = include_str!("assets/studio.css");

/// What the studio serves: one folder.
#[derive(Clone, Debug)]
pub struct Studio {
    root: PathBuf,
}

/// A request as the HTTP layer hands it over.
#[derive(Clone, Copy, Debug)]
pub struct Request<'a> {
    pub method: &'a str,
    /// The path without its query.
    pub path: &'a str,
    pub body: &'a [u8],
}

/// An answer: status, content type and body.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Response {
    pub status: u16,
    pub content_type: &'static str,
    pub body: Vec<u8>,
}

impl Response {
    fn json(status: u16, value: &impl Serialize) -> Response {
        Response {
            status,
            content_type: "application/json",
            body: serde_json::to_vec(value).unwrap_or_else(|_| b"{}".to_vec()),
        }
    }

    fn asset(content_type: &'static str, text: &str) -> Response {
        Response {
            status: 200,
            content_type,
            body: text.as_bytes().to_vec(),
        }
    }

    /// A refusal: `{"error": message}` with a 4xx or 5xx status.
    pub fn error(status: u16, message: impl Into<String>) -> Response {
        Response::json(status, &json!({ "error": message.into() }))
    }
}

/// Why a request was refused: the status and the message the page shows.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Refusal {
    pub status: u16,
    pub message: String,
}

impl Refusal {
    pub fn bad(message: impl Into<String>) -> Refusal {
        Refusal {
            status: 400,
            message: message.into(),
        }
    }
}

impl From<crate::Error> for Refusal {
    fn from(e: crate::Error) -> Refusal {
        let status = match e.exit_code() {
            crate::diag::EXIT_BAD_INPUT | crate::diag::EXIT_FAILURE => 400,
            _ => 500,
        };
        Refusal {
            status,
            message: e.to_string(),
        }
    }
}

pub(crate) type Answer = std::result::Result<Value, Refusal>;

impl Studio {
    /// A studio over `root`, which must be a folder.
    pub fn new(root: &Path) -> crate::Result<Studio> {
        if !root.is_dir() {
            return Err(crate::Error::Io {
                path: root.display().to_string(),
                message: "not a folder: lrc studio serves a folder".to_string(),
            });
        }
        Ok(Studio {
            root: root.to_path_buf(),
        })
    }

    /// The folder served.
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// A path the page named, checked to stay inside the folder.
    pub(crate) fn path(&self, relative: &str) -> std::result::Result<PathBuf, Refusal> {
        crate::io::inside(&self.root, relative).map_err(|m| Refusal {
            status: 403,
            message: m,
        })
    }

    /// A controller the page named: `builtin:NAME` or a file inside the
    /// folder, as the argument `lrc sim` would take.
    pub(crate) fn controller_arg(&self, name: &str) -> std::result::Result<String, Refusal> {
        if let Some(rest) = name.strip_prefix(crate::controllers::BUILTIN_PREFIX) {
            // The planner's `prefer=FILE` would read a file outside the
            // folder's checks.
            if rest.contains("prefer=") {
                return Err(Refusal::bad(
                    "builtin:planner's prefer= option is not available in the studio",
                ));
            }
            return Ok(name.to_string());
        }
        Ok(self.path(name)?.display().to_string())
    }
}

/// Answers one request. Never panics on any input (the HTTP layer still
/// guards it); every refusal is a 4xx with a message.
pub fn handle(studio: &Studio, req: &Request) -> Response {
    if req.body.len() > MAX_BODY {
        return Response::error(413, format!("the body is over {MAX_BODY} bytes"));
    }
    match (req.method, req.path) {
        ("GET", "/" | "/index.html") => Response::asset("text/html; charset=utf-8", INDEX_HTML),
        ("GET", "/studio.js") => Response::asset("text/javascript; charset=utf-8", STUDIO_JS),
        ("GET", "/studio.css") => Response::asset("text/css; charset=utf-8", STUDIO_CSS),
        ("GET", "/api/files") => answer(files(studio)),
        ("POST", path) if path.starts_with("/api/") => {
            let body: Value = match serde_json::from_slice(req.body) {
                Ok(v) => v,
                Err(e) => return Response::error(400, format!("bad JSON: {e}")),
            };
            let result = match path {
                "/api/open" => demonstrate::open(studio, &body),
                "/api/moves" => demonstrate::moves(&body),
                "/api/demo" => demonstrate::check(&body),
                "/api/save" => demonstrate::save(studio, &body),
                "/api/save-world" => world::save(studio, &body),
                "/api/play" => gait::play(studio, &body),
                "/api/verify" => verify::verify(studio, &body),
                "/api/teach/questions" => teach::questions(studio, &body),
                "/api/teach/answer" => teach::answer(studio, &body),
                _ => return Response::error(404, format!("unknown path {path}")),
            };
            answer(result)
        }
        (_, path) if path.starts_with("/api/") || path == "/" => Response::error(
            405,
            format!("{} is not allowed on {path}", req.method),
        ),
        (_, path) => Response::error(404, format!("unknown path {path}")),
    }
}

fn answer(result: Answer) -> Response {
    match result {
        Ok(v) => Response::json(200, &v),
        Err(r) => Response::error(r.status, r.message),
    }
}

/// The files the page can open, by kind, and the built-in controllers.
fn files(studio: &Studio) -> Answer {
    let list = |exts: &[&str]| crate::io::list_relative(&studio.root, exts, 2000);
    let builtins: Vec<String> = crate::controllers::BUILTINS
        .iter()
        .map(|(n, _)| format!("{}{n}", crate::controllers::BUILTIN_PREFIX))
        .collect();
    Ok(json!({
        "folder": studio.root.display().to_string(),
        "demos": list(&["demo"])?,
        "worlds": list(&["world"])?,
        "tables": list(&["lr"])?,
        "models": list(&["json"])?,
        "builtins": builtins,
    }))
}

/// A field of the request body, parsed into `T`, or a 400 that names it.
pub(crate) fn field<T: serde::de::DeserializeOwned>(
    body: &Value,
    name: &str,
) -> std::result::Result<T, Refusal> {
    let v = body
        .get(name)
        .ok_or_else(|| Refusal::bad(format!("the request has no `{name}`")))?;
    serde_json::from_value(v.clone()).map_err(|e| Refusal::bad(format!("`{name}`: {e}")))
}

/// An optional field: absent or null is `None`.
pub(crate) fn optional<T: serde::de::DeserializeOwned>(
    body: &Value,
    name: &str,
) -> std::result::Result<Option<T>, Refusal> {
    match body.get(name) {
        None | Some(Value::Null) => Ok(None),
        Some(_) => field(body, name).map(Some),
    }
}

/// Writes `text` at the page's `path` (ending in `.ext`), refusing to
/// replace an existing file unless the request says `"overwrite": true`.
pub(crate) fn save_text(studio: &Studio, body: &Value, ext: &str, text: &str) -> Answer {
    let relative: String = field(body, "path")?;
    if !relative.ends_with(&format!(".{ext}")) {
        return Err(Refusal::bad(format!("`{relative}`: the file name must end in .{ext}")));
    }
    let path = studio.path(&relative)?;
    let overwrite: bool = optional(body, "overwrite")?.unwrap_or(false);
    if crate::io::exists(&path) && !overwrite {
        return Err(Refusal {
            status: 409,
            message: format!("`{relative}` exists; confirm to overwrite it"),
        });
    }
    crate::io::write_atomic(&path, text.as_bytes())?;
    Ok(json!({ "saved": relative, "text": text }))
}
