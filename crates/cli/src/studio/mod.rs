//! `cuff studio DESIGN [--port P]`: the design in the browser, with a control for each cuff's
//! and strap's adjustable fields. A local HTTP server ([`tiny_http`]) bound to 127.0.0.1 only
//! (a random free port by default) serves one page, the report's ([`crate::report`]), in its
//! studio layout, and a small JSON API:
//!
//! | request | does |
//! |---|---|
//! | `GET /` | a new session (one per tab) and its page |
//! | `POST /api/solve?s=ID` `{"values": {key: number}}` | the values set on the design, checked by the scene validator (refused with its message, status 400), then solved off the request thread: Fast, then the scene's fidelity |
//! | `GET /api/state?s=ID&have=V` | the stage and progress, and the views when newer than version `V` |
//! | `POST /api/save?s=ID` `{"overwrite": bool}` | the design as RON beside the original, `<stem>.studio.ron` (never the original; 409 when it exists and `overwrite` is false) |
//! | `POST /api/close?s=ID` | the tab closed: its session ends |
//!
//! The server stops on Ctrl-C, or a few seconds after the last open tab closed. Every session
//! has its own state, so two tabs do not see each other's changes. A request naming a host
//! other than this server's is refused (no other site's page can talk to it).

mod controls;
mod http;
mod session;

use crate::Failure;
use anyhow::{anyhow, Context};
use http::{error_json, html_response, json_response, new_id, parse_values, query, Response};
use serde::Serialize;
use session::{Base, Session};
use std::collections::HashMap;
use std::io::{Read as _, Write as _};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

#[derive(Debug, clap::Args)]
pub struct StudioArgs {
    /// Scene file (RON) to start from, e.g. designs/h3-shank.ron
    pub design: PathBuf,
    /// Port on 127.0.0.1 (default: a free one, printed with the URL)
    #[arg(long, default_value_t = 0)]
    pub port: u16,
}

/// How long the server waits after its last tab closed (s) before it stops: a reload opens
/// the next page within it.
const CLOSE_GRACE: Duration = Duration::from_secs(4);
/// A session unheard of for this long (its tab died without closing) is dropped.
const SESSION_TIMEOUT: Duration = Duration::from_secs(120);
/// The largest request body read (bytes).
const MAX_BODY: u64 = 1 << 20;

/// The page's data in its studio layout.
#[derive(Serialize)]
struct StudioPage<'a> {
    kind: &'static str,
    session: &'a str,
    design_file: String,
    groups: Vec<controls::Group>,
}

/// The server's state: the design every tab starts from and the tabs' sessions.
struct Studio {
    base: Arc<Base>,
    sessions: Mutex<HashMap<String, Arc<Mutex<Session>>>>,
    /// `host:port` a request must name.
    hosts: [String; 2],
    /// When the last session closed, if none is open.
    emptied: Mutex<Option<Instant>>,
}

pub fn run(args: &StudioArgs) -> Result<i32, Failure> {
    let (raw, scan) = read_base(&args.design)?;
    let server = tiny_http::Server::http(("127.0.0.1", args.port))
        .map_err(|e| Failure::Output(anyhow!("cannot listen on 127.0.0.1:{}: {e}", args.port)))?;
    let port = server
        .server_addr()
        .to_ip()
        .map(|a| a.port())
        .ok_or_else(|| Failure::Output(anyhow!("the server has no IP address")))?;
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst))
        .context("cannot catch Ctrl-C")
        .map_err(Failure::Output)?;
    let studio = Studio {
        base: Arc::new(Base {
            path: args.design.clone(),
            raw,
            scan,
        }),
        sessions: Mutex::new(HashMap::new()),
        hosts: [format!("127.0.0.1:{port}"), format!("localhost:{port}")],
        emptied: Mutex::new(None),
    };
    println!(
        "cuff studio: {} at http://127.0.0.1:{port}/ (Ctrl-C stops it)",
        args.design.display()
    );
    while !stop.load(Ordering::SeqCst) && !studio.all_closed() {
        match server.recv_timeout(Duration::from_millis(200)) {
            Ok(Some(rq)) => studio.handle(rq),
            Ok(None) => studio.expire(),
            Err(e) => return Err(Failure::Output(anyhow!("the server failed: {e}"))),
        }
    }
    // whoever started the server may have stopped reading its output: no panic for that
    let _ = writeln!(std::io::stdout(), "cuff studio: stopped");
    Ok(0)
}

/// The scene file parsed and validated (a bad one is refused before the server starts), with
/// the scan its limb names.
fn read_base(
    path: &Path,
) -> Result<
    (
        cuff_strap::scene::SceneFile,
        Option<cuff_strap::scene::scan::LoadedScan>,
    ),
    Failure,
> {
    let (_, scan) = crate::common::scan::read_scene(path)?;
    let text = std::fs::read_to_string(path)
        .map_err(|e| Failure::Input(format!("cannot read {}: {e}", path.display())))?;
    let raw = cuff_strap::scene::parse_scene(&text, &path.display().to_string())
        .map_err(|e| Failure::Input(e.to_string()))?;
    Ok((raw, scan))
}

impl Studio {
    fn handle(&self, mut rq: tiny_http::Request) {
        let host_ok = rq
            .headers()
            .iter()
            .find(|h| h.field.equiv("Host"))
            .is_some_and(|h| self.hosts.iter().any(|a| h.value.as_str() == a));
        let url = rq.url().to_string();
        let path = url.split('?').next().unwrap_or("").to_string();
        let mut body = String::new();
        let read = rq.as_reader().take(MAX_BODY).read_to_string(&mut body);
        let method = rq.method().clone();
        let response = if !host_ok {
            error_json(403, "this server answers only pages it served itself")
        } else if read.is_err() {
            error_json(400, "the request body is not UTF-8 text")
        } else {
            use tiny_http::Method::{Get, Post};
            match (method, path.as_str()) {
                (Get, "/") => self.page(),
                (Get, "/api/state") => self.with_session(&url, |s| state(s, &url)),
                (Post, "/api/solve") => self.with_session(&url, |s| self.solve(s, &body)),
                (Post, "/api/save") => self.with_session(&url, |s| self.save(s, &body)),
                (Post, "/api/close") => self.close(&url),
                _ => error_json(404, "no such page"),
            }
        };
        // a client that went away needs no answer
        let _ = rq.respond(response);
    }

    fn page(&self) -> Response {
        let id = new_id();
        let raw = self.base.raw.clone();
        let data = StudioPage {
            kind: "studio",
            session: &id,
            design_file: self.base.path.display().to_string(),
            groups: controls::groups(&raw),
        };
        let file = self.base.path.file_name().map_or_else(
            || self.base.path.display().to_string(),
            |f| f.to_string_lossy().into_owned(),
        );
        let title = format!("cuff studio: {file}");
        let html = match crate::report::html::page(&title, "change a value: it re-solves", &data) {
            Ok(h) => h,
            Err(e) => return error_json(500, &e.to_string()),
        };
        if let Ok(mut m) = self.sessions.lock() {
            m.insert(id, Arc::new(Mutex::new(Session::new(raw))));
        }
        if let Ok(mut e) = self.emptied.lock() {
            *e = None;
        }
        html_response(html)
    }

    /// Run `f` on the session the request's `s` names (404 when none).
    fn with_session(
        &self,
        url: &str,
        f: impl FnOnce(&Arc<Mutex<Session>>) -> Response,
    ) -> Response {
        let found = query(url, "s")
            .and_then(|id| self.sessions.lock().ok().and_then(|m| m.get(id).cloned()));
        match found {
            Some(s) => {
                if let Ok(mut g) = s.lock() {
                    g.last_seen = Instant::now();
                }
                f(&s)
            }
            None => error_json(404, "no such session: reload the page"),
        }
    }

    fn solve(&self, session: &Arc<Mutex<Session>>, body: &str) -> Response {
        let Ok(mut s) = session.lock() else {
            return error_json(500, "the session is broken");
        };
        let mut raw = self.base.raw.clone();
        let values = match parse_values(body) {
            Ok(v) => v,
            Err(e) => return error_json(400, &e),
        };
        // the first control that differs from the accepted design is the one to blame
        let changed = values
            .iter()
            .find(|(k, v)| controls::value(&s.raw, k) != Some(*v))
            .map(|(k, _)| k.clone());
        for (k, v) in &values {
            if let Err(e) = controls::apply(&mut raw, k, *v) {
                return error_json(400, &e);
            }
        }
        if let Err(e) = session::validate(&self.base, &raw) {
            let body = serde_json::json!({ "error": e, "key": changed });
            return json_response(400, body.to_string());
        }
        let generation = s.accept(raw.clone());
        drop(s);
        session::spawn_solve(self.base.clone(), session.clone(), generation, raw);
        json_response(
            200,
            serde_json::json!({ "generation": generation }).to_string(),
        )
    }

    fn save(&self, session: &Arc<Mutex<Session>>, body: &str) -> Response {
        let overwrite = serde_json::from_str::<serde_json::Value>(body)
            .ok()
            .and_then(|v| v["overwrite"].as_bool())
            .unwrap_or(false);
        let raw = match session.lock() {
            Ok(s) => s.raw.clone(),
            Err(_) => return error_json(500, "the session is broken"),
        };
        let to = saved_path(&self.base.path);
        let shown = to.display().to_string();
        if to.exists() && !overwrite {
            let body = serde_json::json!({ "error": format!("{shown} exists"), "path": shown });
            return json_response(409, body.to_string());
        }
        let written = cuff_strap::scene::to_ron(&raw)
            .map_err(|e| anyhow!("cannot write the scene as RON: {e}"))
            .and_then(|ron| crate::common::output::write_atomic(&to, ron.as_bytes()));
        match written {
            Ok(()) => json_response(200, serde_json::json!({ "path": shown }).to_string()),
            Err(e) => error_json(500, &format!("{e:#}")),
        }
    }

    fn close(&self, url: &str) -> Response {
        if let (Some(id), Ok(mut m)) = (query(url, "s"), self.sessions.lock()) {
            if m.remove(id).is_some() && m.is_empty() {
                if let Ok(mut e) = self.emptied.lock() {
                    *e = Some(Instant::now());
                }
            }
        }
        json_response(200, "{}".into())
    }

    /// Drop the sessions whose tabs went silent.
    fn expire(&self) {
        if let Ok(mut m) = self.sessions.lock() {
            let before = m.len();
            m.retain(|_, s| {
                s.lock()
                    .is_ok_and(|s| s.last_seen.elapsed() < SESSION_TIMEOUT)
            });
            if before > 0 && m.is_empty() {
                if let Ok(mut e) = self.emptied.lock() {
                    *e = Some(Instant::now());
                }
            }
        }
    }

    /// Every tab that was opened has closed, longer ago than [`CLOSE_GRACE`].
    fn all_closed(&self) -> bool {
        self.emptied
            .lock()
            .is_ok_and(|e| e.is_some_and(|t| t.elapsed() > CLOSE_GRACE))
    }
}

/// Where "save" writes: `<stem>.studio.ron` beside the original, never the original itself.
fn saved_path(original: &Path) -> PathBuf {
    let stem = original
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "design".into());
    original.with_file_name(format!("{stem}.studio.ron"))
}

/// The session's stage and progress, with its views when newer than the page's `have`.
fn state(session: &Arc<Mutex<Session>>, url: &str) -> Response {
    let have: i64 = query(url, "have")
        .and_then(|h| h.parse().ok())
        .unwrap_or(-1);
    let Ok(s) = session.lock() else {
        return error_json(500, "the session is broken");
    };
    let head = serde_json::json!({
        "stage": s.stage.word(),
        "progress": s.progress(),
        "generation": s.generation,
        "version": s.version,
        "current_fidelity": s.current.as_ref().map(|c| c.1),
    })
    .to_string();
    let mut body = head[..head.len() - 1].to_string();
    if s.version as i64 > have {
        let view = |v: Option<&Arc<String>>| v.map_or("null".to_string(), |j| j.to_string());
        body.push_str(&format!(
            ",\"current\":{},\"previous\":{}",
            view(s.current.as_ref().map(|c| &c.0)),
            view(s.previous.as_ref())
        ));
    }
    body.push('}');
    json_response(200, body)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn saving_never_names_the_original() {
        let p = Path::new("designs/h3-shank.ron");
        assert_eq!(saved_path(p), Path::new("designs/h3-shank.studio.ron"));
        assert_ne!(saved_path(p), p);
    }
}
