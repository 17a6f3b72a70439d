//! `cargo xtask serve`: a small static file server for web/ on 127.0.0.1, from the standard library. It sends
//! the brotli or gzip copies `cargo xtask build` writes beside the modules (`Content-Encoding`, `Vary`), an
//! ETag (the content hash) on every file, and lets browsers keep for good a module URL whose `?v=` is that
//! hash; everything else is `no-cache` (revalidated on each load, a 304 when unchanged).

use crate::root;
use std::io::{BufRead, BufReader, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Component, Path, PathBuf};

/// Parses `[--port N] [--no-build]`, builds unless told not to, and serves until stopped.
pub fn command(args: &[String]) -> Result<(), String> {
    let mut port: u16 = 8080;
    let mut build = true;
    let mut rest = args.iter();
    while let Some(arg) = rest.next() {
        match arg.as_str() {
            "--port" => {
                let value = rest.next().ok_or("--port needs a number")?;
                port = value.parse().map_err(|_| format!("--port {value}: not a port number (0..65535)"))?;
            }
            "--no-build" => build = false,
            other => return Err(format!("serve: unknown option '{other}' (allowed: --port N, --no-build)")),
        }
    }
    if build {
        crate::build::build()?;
    }
    let web = root().join("web");
    if !web.join("pkg/puma_lab_bg.wasm").exists() || !web.join("pkg/modules.js").exists() {
        return Err("web/pkg/ is empty: run `cargo xtask build` (or serve without --no-build)".into());
    }
    let listener = TcpListener::bind(("127.0.0.1", port))
        .map_err(|e| format!("cannot listen on 127.0.0.1:{port}: {e}"))?;
    let address = listener.local_addr().map_err(|e| e.to_string())?;
    println!("Serving PUMA Lab at http://{address}/  (Ctrl-C stops)");
    std::io::stdout().flush().ok();
    for stream in listener.incoming().flatten() {
        let web = web.clone();
        std::thread::spawn(move || {
            let _ = handle(stream, &web);
        });
    }
    Ok(())
}

/// The MIME type for a file name.
fn mime(path: &Path) -> &'static str {
    match path.extension().and_then(|e| e.to_str()).unwrap_or("") {
        "html" => "text/html; charset=utf-8",
        "js" | "mjs" => "text/javascript; charset=utf-8",
        "css" => "text/css; charset=utf-8",
        "wasm" => "application/wasm",
        "json" => "application/json",
        "svg" => "image/svg+xml",
        "png" => "image/png",
        "ts" => "text/plain; charset=utf-8",
        "ico" => "image/x-icon",
        _ => "application/octet-stream",
    }
}

/// Maps a request path to a file under `web`, refusing anything that climbs out of it.
fn resolve(web: &Path, target: &str) -> Option<PathBuf> {
    let path = target.split(['?', '#']).next().unwrap_or("/");
    let mut out = web.to_path_buf();
    for component in Path::new(path.trim_start_matches('/')).components() {
        match component {
            Component::Normal(part) => out.push(part),
            Component::CurDir => {}
            _ => return None,
        }
    }
    if out.is_dir() {
        out.push("index.html");
    }
    out.is_file().then_some(out)
}

/// The request's headers that the server reads.
#[derive(Debug, Default)]
struct Request {
    accept_encoding: String,
    if_none_match: Option<String>,
}

fn handle(stream: TcpStream, web: &Path) -> std::io::Result<()> {
    let mut reader = BufReader::new(stream.try_clone()?);
    let mut request_line = String::new();
    reader.read_line(&mut request_line)?;
    let mut request = Request::default();
    let mut line = String::new();
    while reader.read_line(&mut line)? > 2 {
        if let Some((name, value)) = line.split_once(':') {
            let value = value.trim().to_string();
            match name.trim().to_ascii_lowercase().as_str() {
                "accept-encoding" => request.accept_encoding = value,
                "if-none-match" => request.if_none_match = Some(value),
                _ => {}
            }
        }
        line.clear();
    }
    let mut parts = request_line.split_whitespace();
    let (method, target) = (parts.next().unwrap_or(""), parts.next().unwrap_or("/"));
    let mut stream = stream;
    if method != "GET" && method != "HEAD" {
        return respond(
            &mut stream,
            "405 Method Not Allowed",
            &[("Content-Type", "text/plain")],
            b"only GET and HEAD\n",
            true,
        );
    }
    let Some(file) = resolve(web, target) else {
        return respond(
            &mut stream,
            "404 Not Found",
            &[("Content-Type", "text/plain")],
            b"not found\n",
            method == "GET",
        );
    };
    let body = std::fs::read(&file)?;
    let hash = crate::build::content_hash(&body);
    // A `?v=` naming the file's current content may be kept for good (pkg/modules.js writes such URLs for
    // the modules); everything else (index.html, the loader, the table itself) is revalidated on each load.
    let versioned = query_value(target, "v").is_some_and(|v| v == hash);
    let cache_control = if versioned { "public, max-age=31536000, immutable" } else { "no-cache" };
    let (encoding, body) = match precompressed(&file, &request.accept_encoding) {
        Some((encoding, bytes)) => (Some(encoding), bytes),
        None => (None, body),
    };
    let etag = match encoding {
        Some(encoding) => format!("\"{hash}-{encoding}\""),
        None => format!("\"{hash}\""),
    };
    let mut headers =
        vec![("Content-Type", mime(&file)), ("Cache-Control", cache_control), ("ETag", etag.as_str())];
    if let Some(encoding) = encoding {
        headers.push(("Content-Encoding", encoding));
    }
    if has_precompressed(&file) {
        headers.push(("Vary", "Accept-Encoding"));
    }
    let matches = request.if_none_match.as_deref().is_some_and(|tags| {
        tags.split(',').map(|tag| tag.trim().trim_start_matches("W/")).any(|tag| tag == etag || tag == "*")
    });
    if matches {
        return respond(&mut stream, "304 Not Modified", &headers, b"", false);
    }
    respond(&mut stream, "200 OK", &headers, &body, method == "GET")
}

/// The value of `key` in `target`'s query string, if any.
fn query_value<'a>(target: &'a str, key: &str) -> Option<&'a str> {
    let query = target.split_once('?')?.1.split('#').next()?;
    query.split('&').find_map(|pair| pair.strip_prefix(key)?.strip_prefix('='))
}

/// Whether `encoding` (`br`, `gzip`) is acceptable by an `Accept-Encoding` header (a `q=0` refuses it).
fn accepts(accept_encoding: &str, encoding: &str) -> bool {
    accept_encoding.split(',').any(|item| {
        let mut parts = item.split(';').map(str::trim);
        parts.next().is_some_and(|name| name.eq_ignore_ascii_case(encoding))
            && !parts.any(|p| p.strip_prefix("q=").and_then(|q| q.trim().parse::<f64>().ok()) == Some(0.0))
    })
}

/// The file's copy in `file`.`ext`, if there is one at least as new as the file itself (a stale copy is
/// never served).
fn fresh_copy(file: &Path, ext: &str) -> Option<PathBuf> {
    let copy = PathBuf::from(format!("{}.{ext}", file.display()));
    let modified = |path: &Path| std::fs::metadata(path).and_then(|m| m.modified()).ok();
    (modified(&copy)? >= modified(file)?).then_some(copy)
}

fn has_precompressed(file: &Path) -> bool {
    fresh_copy(file, "br").is_some() || fresh_copy(file, "gz").is_some()
}

/// The precompressed copy `cargo xtask build` wrote beside `file` that the client accepts: brotli, else
/// gzip; with its `Content-Encoding` name.
fn precompressed(file: &Path, accept_encoding: &str) -> Option<(&'static str, Vec<u8>)> {
    [("br", "br"), ("gzip", "gz")].into_iter().find_map(|(encoding, ext)| {
        if !accepts(accept_encoding, encoding) {
            return None;
        }
        Some((encoding, std::fs::read(fresh_copy(file, ext)?).ok()?))
    })
}

fn respond(
    stream: &mut TcpStream,
    status: &str,
    headers: &[(&str, &str)],
    body: &[u8],
    with_body: bool,
) -> std::io::Result<()> {
    let mut head = format!("HTTP/1.1 {status}\r\n");
    for (name, value) in headers {
        head.push_str(&format!("{name}: {value}\r\n"));
    }
    if !status.starts_with("304") {
        head.push_str(&format!("Content-Length: {}\r\n", body.len()));
    }
    head.push_str("Connection: close\r\n\r\n");
    stream.write_all(head.as_bytes())?;
    if with_body {
        stream.write_all(body)?;
    }
    stream.flush()
}

#[cfg(test)]
mod tests {
    use super::{accepts, query_value};

    #[test]
    fn accept_encoding_is_read_with_its_weights() {
        assert!(accepts("gzip, deflate, br, zstd", "br"));
        assert!(accepts("gzip;q=1.0, br;q=0.5", "br"));
        assert!(!accepts("gzip, br;q=0", "br"));
        assert!(!accepts("gzip, br; q=0.000", "br"));
        assert!(!accepts("identity", "gzip"));
        assert!(!accepts("", "gzip"));
    }

    #[test]
    fn the_version_is_read_from_the_query() {
        assert_eq!(query_value("/pkg/webgpu/puma_lab.js?v=00ff", "v"), Some("00ff"));
        assert_eq!(query_value("/pkg/webgpu/puma_lab.js?x=1&v=ab#top", "v"), Some("ab"));
        assert_eq!(query_value("/pkg/webgpu/puma_lab.js", "v"), None);
        assert_eq!(query_value("/pkg/webgpu/puma_lab.js?version=1", "v"), None);
    }
}
