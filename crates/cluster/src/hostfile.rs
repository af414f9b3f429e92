//! The hostfile: one `host:port` a line, process 0 first (timely's format; `#` starts a
//! comment, blank lines are skipped), checked before any connection is tried.

use std::path::Path;

use crate::ClusterError;

/// The addresses listed in the hostfile text `text` (named `shown` in messages).
///
/// # Errors
/// [`ClusterError::Hostfile`] for a line that is not `host:port`, a port of 0 or out of range,
/// the same address twice, or no address at all.
pub fn parse_hostfile(text: &str, shown: &str) -> Result<Vec<String>, ClusterError> {
    let bad = |line: usize, why: String| ClusterError::Hostfile { file: shown.to_string(), line, why };
    let mut addresses: Vec<String> = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let Some((host, port)) = line.rsplit_once(':') else {
            return Err(bad(i + 1, format!("{line:?} is not host:port")));
        };
        let host = host.trim_start_matches('[').trim_end_matches(']');
        if host.is_empty() || host.chars().any(|c| c.is_whitespace() || c.is_control()) {
            return Err(bad(i + 1, format!("{line:?} has no host name")));
        }
        match port.parse::<u16>() {
            Ok(p) if p > 0 => {}
            _ => return Err(bad(i + 1, format!("{port:?} is not a port (1 to 65535)"))),
        }
        if let Some(first) = addresses.iter().position(|a| a == line) {
            return Err(bad(i + 1, format!("{line} is listed twice (first as process {first})")));
        }
        addresses.push(line.to_string());
    }
    if addresses.is_empty() {
        return Err(bad(0, "no host:port line".into()));
    }
    Ok(addresses)
}

/// [`parse_hostfile`] of the file at `path`.
///
/// # Errors
/// [`ClusterError::Hostfile`], or [`ClusterError::Io`] when it cannot be read.
pub fn read_hostfile(path: &Path) -> Result<Vec<String>, ClusterError> {
    let shown = path.display().to_string();
    // A hostfile is a line per process: a megabyte is tens of thousands of them.
    let bytes = interlock_model::bounded::read_file_within(path, 1 << 20)
        .map_err(|e| ClusterError::Io(format!("{shown}: {e}")))?;
    let text = String::from_utf8(bytes).map_err(|_| ClusterError::Io(format!("{shown}: not UTF-8 text")))?;
    parse_hostfile(&text, &shown)
}

/// A hostfile of `n` loopback addresses on ports free now (the launcher's).
///
/// # Errors
/// [`ClusterError::Io`] when no port can be had.
pub fn loopback_hostfile(n: usize) -> Result<Vec<String>, ClusterError> {
    // Bind them all before releasing any, so the ports are distinct.
    let listeners: Vec<std::net::TcpListener> = (0..n)
        .map(|_| std::net::TcpListener::bind("127.0.0.1:0"))
        .collect::<Result<_, _>>()
        .map_err(|e| ClusterError::Io(format!("finding free ports: {e}")))?;
    listeners
        .iter()
        .map(|l| {
            l.local_addr().map(|a| a.to_string()).map_err(|e| ClusterError::Io(format!("finding free ports: {e}")))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn good_lines_parse_and_bad_ones_are_named() {
        let ok = parse_hostfile("# two\n127.0.0.1:2101\n\nhost-b:2102  # the second\n[::1]:9\n", "h").expect("ok");
        assert_eq!(ok, ["127.0.0.1:2101", "host-b:2102", "[::1]:9"]);
        for (text, line, word) in [
            ("127.0.0.1", 1, "host:port"),
            ("a:1\nb:0", 2, "port"),
            ("a:1\nb:99999", 2, "port"),
            ("a:1\na:1", 2, "twice"),
            (":80", 1, "host"),
            ("# nothing\n", 0, "no host"),
        ] {
            match parse_hostfile(text, "h") {
                Err(ClusterError::Hostfile { line: l, why, .. }) => {
                    assert_eq!(l, line, "{text:?}");
                    assert!(why.contains(word), "{text:?}: {why}");
                }
                other => panic!("{text:?}: {other:?}"),
            }
        }
    }

    #[test]
    fn loopback_ports_are_distinct() {
        let a = loopback_hostfile(4).expect("ports");
        let mut b = a.clone();
        b.sort();
        b.dedup();
        assert_eq!(b.len(), 4);
        assert!(a.iter().all(|x| x.starts_with("127.0.0.1:")));
    }
}
