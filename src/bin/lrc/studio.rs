//! `lrc studio [FOLDER] [--port N]`: the demonstrator page on 127.0.0.1.
//!
//! The HTTP layer only: tiny_http's blocking server, one request at a
//! time, each body read up to `lrc::studio::MAX_BODY` bytes and answered by
//! `lrc::studio::handle` inside a panic guard, so a bug in a handler is a
//! 500 for that request and the server goes on serving.

use std::io::Read;
use std::path::PathBuf;
use std::process::ExitCode;

use lrc::studio::{self, Request, Response, Studio, MAX_BODY};

/// Serve the demonstrator page (demonstrate by clicking, watch a gait) for
/// the files of FOLDER on 127.0.0.1 until Ctrl-C.
#[derive(clap::Args)]
pub struct Args {
    /// The folder whose demonstrations, worlds and tables the page opens
    /// and where it saves; nothing outside it is read or written.
    #[arg(default_value = ".")]
    pub folder: PathBuf,
    /// The port on 127.0.0.1; 0 picks a free one.
    #[arg(long, default_value_t = 8421)]
    pub port: u16,
}

pub fn run(args: Args) -> lrc::Result<ExitCode> {
    let studio = Studio::new(&args.folder)?;
    let server = tiny_http::Server::http(("127.0.0.1", args.port))
        .map_err(|e| lrc::Error::usage(format!("--port {}: cannot listen: {e}", args.port)))?;
    let addr = server
        .server_addr()
        .to_ip()
        .ok_or_else(|| lrc::Error::internal("the server has no IP address"))?;
    outln!(
        "lrc studio: serving {} at http://{addr}/ (Ctrl-C stops it)",
        args.folder.display()
    );
    for mut request in server.incoming_requests() {
        let response = answer(&studio, &mut request);
        let content_type =
            tiny_http::Header::from_bytes(&b"Content-Type"[..], response.content_type.as_bytes())
                .expect("a static header is valid");
        let reply = tiny_http::Response::from_data(response.body)
            .with_status_code(response.status)
            .with_header(content_type);
        // A client that went away is no reason to stop serving.
        let _ = request.respond(reply);
    }
    Ok(ExitCode::SUCCESS)
}

/// One request's answer: the body bounded, the handler guarded.
fn answer(studio: &Studio, request: &mut tiny_http::Request) -> Response {
    if request.body_length().is_some_and(|n| n > MAX_BODY) {
        return Response::error(413, format!("the body is over {MAX_BODY} bytes"));
    }
    let mut body = Vec::new();
    if let Err(e) = request
        .as_reader()
        .take(MAX_BODY as u64 + 1)
        .read_to_end(&mut body)
    {
        return Response::error(400, format!("cannot read the body: {e}"));
    }
    if body.len() > MAX_BODY {
        return Response::error(413, format!("the body is over {MAX_BODY} bytes"));
    }
    let method = request.method().as_str().to_string();
    let url = request.url().to_string();
    let path = url.split('?').next().unwrap_or("");
    let req = Request {
        method: &method,
        path,
        body: &body,
    };
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        studio::handle(studio, &req)
    }))
    .unwrap_or_else(|_| Response::error(500, "internal error: the handler panicked (a bug in lrc)"))
}
