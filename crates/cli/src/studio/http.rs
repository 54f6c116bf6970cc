//! The studio's HTTP plumbing: JSON responses, query parameters, session ids and the body of a
//! solve request.

/// A response with a body of bytes in memory.
pub(crate) type Response = tiny_http::Response<std::io::Cursor<Vec<u8>>>;

/// A response with a JSON body.
pub(crate) fn json_response(status: u16, body: String) -> Response {
    let r = tiny_http::Response::from_string(body).with_status_code(status);
    match tiny_http::Header::from_bytes("Content-Type", "application/json") {
        Ok(h) => r.with_header(h),
        Err(()) => r,
    }
}

/// A response `{"error": message}`.
pub(crate) fn error_json(status: u16, message: &str) -> Response {
    json_response(status, serde_json::json!({ "error": message }).to_string())
}

/// The value of query parameter `name` in `url`.
pub(crate) fn query<'a>(url: &'a str, name: &str) -> Option<&'a str> {
    let q = url.split_once('?')?.1;
    q.split('&')
        .filter_map(|kv| kv.split_once('='))
        .find(|(k, _)| *k == name)
        .map(|(_, v)| v)
}

/// A fresh session id, unguessable by another page: a counter hashed with this process's
/// random keys.
pub(crate) fn new_id() -> String {
    use std::hash::{BuildHasher, Hasher};
    use std::sync::atomic::{AtomicU64, Ordering};
    static NEXT: AtomicU64 = AtomicU64::new(0);
    let mut h = std::collections::hash_map::RandomState::new().build_hasher();
    h.write_u64(NEXT.fetch_add(1, Ordering::Relaxed));
    format!("{:016x}", h.finish())
}

/// A response with an HTML page.
pub(crate) fn html_response(html: String) -> Response {
    let r = tiny_http::Response::from_string(html);
    match tiny_http::Header::from_bytes("Content-Type", "text/html; charset=utf-8") {
        Ok(h) => r.with_header(h),
        Err(()) => r,
    }
}

/// The `{"values": {key: number}}` of a solve request.
pub(crate) fn parse_values(body: &str) -> Result<Vec<(String, f64)>, String> {
    let v: serde_json::Value =
        serde_json::from_str(body).map_err(|e| format!("the request is not JSON: {e}"))?;
    let map = v["values"]
        .as_object()
        .ok_or("the request names no values")?;
    map.iter()
        .map(|(k, x)| {
            x.as_f64()
                .map(|x| (k.clone(), x))
                .ok_or_else(|| format!("{k}: {x} is not a number"))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn session_ids_differ() {
        assert_ne!(new_id(), new_id());
    }

    #[test]
    fn query_finds_its_parameter() {
        assert_eq!(query("/api/state?s=ab&have=3", "have"), Some("3"));
        assert_eq!(query("/api/state?s=ab", "s"), Some("ab"));
        assert_eq!(query("/api/state", "s"), None);
    }

    #[test]
    fn values_must_be_numbers() {
        assert!(parse_values(r#"{"values":{"cuff.0.width_mm":40}}"#).is_ok());
        assert!(parse_values(r#"{"values":{"cuff.0.width_mm":null}}"#).is_err());
        assert!(parse_values("[]").is_err());
    }
}
