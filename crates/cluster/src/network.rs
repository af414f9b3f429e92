//! The connections between the processes, made here rather than by timely's own networking, for
//! two reasons timely leaves to its caller:
//!
//! * **Quiet.** Timely's connection loop prints every failed attempt on standard output, which
//!   belongs to the command (`analyze --json`). Here attempts are silent and bounded by
//!   [`ClusterSpec::timeout`].
//! * **A lost peer is an error, not a panic.** Timely's network threads panic when a connection
//!   breaks, and the panic spreads through every worker. Here each connection is a [`Peer`]
//!   stream that records the loss in [`Links`] instead of failing: a read that finds the
//!   connection gone waits for good (the run is over), a write to it is dropped. The workers
//!   look at [`Links::is_lost`] whenever they wait for the others and stop, and the run returns
//!   [`ClusterError::LostPeer`]. The threads of a lost run's connections are left waiting (two
//!   a peer): a process that goes on after the error keeps them.
//!
//! A clean end is told from a loss by timely's own framing: a peer that is done sends a message
//! header of length zero, then closes. [`Peer`] follows the headers it reads (48 bytes: channel,
//! source, target range, length, sequence number; big-endian) to know when that came.

use std::io::{self, Read, Write};
use std::net::{Shutdown, TcpListener, TcpStream};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use timely::communication::allocator::zero_copy::initialize::initialize_networking_from_sockets;
use timely::communication::allocator::zero_copy::stream::Stream;
use timely::communication::allocator::{AllocatorBuilder, ProcessBuilder};

use crate::{ClusterError, ClusterSpec};

/// The state of a run's connections, shared by its connection threads and its workers.
#[derive(Debug, Default)]
pub(crate) struct Links {
    lost: AtomicBool,
    /// The first peer lost, and why.
    first: Mutex<Option<(usize, String)>>,
}

impl Links {
    /// Whether a connection to another process broke.
    pub(crate) fn is_lost(&self) -> bool {
        self.lost.load(Ordering::SeqCst)
    }

    fn lose(&self, peer: usize, why: String) {
        let mut first = self.first.lock().unwrap_or_else(|e| e.into_inner());
        if first.is_none() {
            *first = Some((peer, why));
        }
        self.lost.store(true, Ordering::SeqCst);
    }

    /// The error of a run on process `process` whose connection broke, if one did.
    pub(crate) fn error(&self, process: usize) -> Option<ClusterError> {
        let first = self.first.lock().unwrap_or_else(|e| e.into_inner()).clone();
        first.map(|(peer, reason)| ClusterError::LostPeer { process, peer, reason })
    }
}

/// Bytes of timely's message header.
const HEADER: usize = 48;
/// Where its payload length is.
const LENGTH_AT: usize = 32;

/// One connection to process `peer`, as timely's network threads use it (see the module).
pub(crate) struct Peer {
    stream: TcpStream,
    peer: usize,
    links: Arc<Links>,
    /// The header being read, and how much of it has arrived.
    header: [u8; HEADER],
    header_len: usize,
    /// Payload bytes of the current message still to come.
    payload_left: usize,
    /// The peer's closing header (length zero) arrived: an end of stream now is clean.
    closed_cleanly: bool,
}

impl Peer {
    fn new(stream: TcpStream, peer: usize, links: Arc<Links>) -> Peer {
        Peer { stream, peer, links, header: [0; HEADER], header_len: 0, payload_left: 0, closed_cleanly: false }
    }

    /// Follows timely's framing over `bytes`, just read.
    fn follow(&mut self, mut bytes: &[u8]) {
        while !bytes.is_empty() {
            if self.payload_left > 0 {
                let skip = self.payload_left.min(bytes.len());
                self.payload_left -= skip;
                bytes = &bytes[skip..];
                continue;
            }
            let take = (HEADER - self.header_len).min(bytes.len());
            self.header[self.header_len..self.header_len + take].copy_from_slice(&bytes[..take]);
            self.header_len += take;
            bytes = &bytes[take..];
            if self.header_len == HEADER {
                self.header_len = 0;
                let mut length = [0u8; 8];
                length.copy_from_slice(&self.header[LENGTH_AT..LENGTH_AT + 8]);
                let length = u64::from_be_bytes(length);
                self.payload_left = usize::try_from(length).unwrap_or(usize::MAX);
                if length == 0 {
                    self.closed_cleanly = true;
                }
            }
        }
    }

    /// The connection is gone: recorded, and this thread waits for good (the run is over).
    fn lost(&self, why: String) -> ! {
        self.links.lose(self.peer, why);
        loop {
            std::thread::park();
        }
    }
}

impl Read for Peer {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        loop {
            match self.stream.read(buf) {
                Ok(0) if self.closed_cleanly => return Ok(0),
                Ok(0) => self.lost("the connection closed".into()),
                Ok(n) => {
                    self.follow(&buf[..n]);
                    return Ok(n);
                }
                Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
                Err(e) => self.lost(e.to_string()),
            }
        }
    }
}

impl Write for Peer {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        if self.links.is_lost() {
            return Ok(buf.len());
        }
        match self.stream.write(buf) {
            Ok(n) => Ok(n),
            Err(e) if e.kind() == io::ErrorKind::Interrupted => Err(e),
            Err(e) => {
                self.links.lose(self.peer, e.to_string());
                Ok(buf.len())
            }
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        match self.stream.flush() {
            Err(e) if !self.links.is_lost() => {
                self.links.lose(self.peer, e.to_string());
                Ok(())
            }
            _ => Ok(()),
        }
    }
}

impl Stream for Peer {
    fn try_clone(&self) -> io::Result<Self> {
        Ok(Peer::new(self.stream.try_clone()?, self.peer, self.links.clone()))
    }

    fn set_nonblocking(&self, nonblocking: bool) -> io::Result<()> {
        self.stream.set_nonblocking(nonblocking)
    }

    fn shutdown(&self, how: Shutdown) -> io::Result<()> {
        // At the end of a run; a peer already gone has nothing to hear.
        let _ = self.stream.shutdown(how);
        Ok(())
    }
}

/// A run's communication: timely's allocators, what must outlive the workers (the connection
/// threads), and the state of the connections.
pub(crate) struct Communication {
    pub(crate) builders: Vec<AllocatorBuilder>,
    guard: Box<dyn std::any::Any + Send>,
    pub(crate) links: Arc<Links>,
    /// This process's index.
    process: usize,
}

impl Communication {
    /// Timely's communication among `workers` threads of this process alone.
    pub(crate) fn local(workers: usize) -> Result<Communication, ClusterError> {
        let config = if workers <= 1 { timely::Config::thread() } else { timely::Config::process(workers) };
        let (builders, guard) = config.communication.try_build().map_err(ClusterError::Timely)?;
        Ok(Communication { builders, guard, links: Arc::default(), process: 0 })
    }

    /// Ends a run: its connections are closed (their threads joined), or, when one broke, left
    /// waiting and the loss returned.
    pub(crate) fn end(self) -> Result<(), ClusterError> {
        match self.links.error(self.process) {
            Some(e) => {
                // The threads of the lost connection wait for good: joining them would too.
                std::mem::forget(self.guard);
                Err(e)
            }
            None => Ok(()),
        }
    }
}

/// How long a connecting process waits between attempts.
const RETRY: Duration = Duration::from_millis(100);

/// Connects this process to the others within the timeout: it dials every process before it in
/// the hostfile and takes the calls of every process after it, each caller sending its index
/// first (as timely does).
pub(crate) fn connect(spec: &ClusterSpec) -> Result<Communication, ClusterError> {
    spec.check()?;
    let me = spec.process;
    let n = spec.addresses.len();
    let deadline = Instant::now() + spec.timeout;
    let unreachable = || ClusterError::Unreachable {
        process: me,
        processes: n,
        seconds: spec.timeout.as_secs(),
        address: spec.addresses[me].clone(),
    };
    let listener = TcpListener::bind(spec.addresses[me].as_str())
        .map_err(|e| ClusterError::Timely(format!("cannot listen at {}: {e}", spec.addresses[me])))?;
    let callers = std::thread::scope(|scope| {
        let callers = scope.spawn(|| accept(&listener, me, n, deadline));
        let mut dialled = Vec::with_capacity(me);
        for (peer, address) in spec.addresses.iter().enumerate().take(me) {
            dialled.push(dial(address, me, deadline).map(|s| (peer, s)));
        }
        let callers = callers.join().unwrap_or(None);
        (dialled.into_iter().collect::<Option<Vec<_>>>(), callers)
    });
    let (Some(dialled), Some(called)) = callers else { return Err(unreachable()) };
    let links = Arc::new(Links::default());
    let mut sockets: Vec<Option<Peer>> = (0..n).map(|_| None).collect();
    for (peer, stream) in dialled.into_iter().chain(called) {
        sockets[peer] = Some(Peer::new(stream, peer, links.clone()));
    }
    let hooks = timely::communication::Hooks::default();
    let process = ProcessBuilder::new_typed_vector(spec.workers, hooks.refill.clone(), hooks.spill.clone());
    let (builders, guard) = initialize_networking_from_sockets(process, sockets, me, spec.workers, hooks)
        .map_err(|e| ClusterError::Timely(format!("starting the connections: {e}")))?;
    let builders = builders.into_iter().map(AllocatorBuilder::Tcp).collect();
    Ok(Communication { builders, guard: Box::new(guard), links, process: me })
}

/// A connection to `address`, retried until `deadline`, that has told the other side we are
/// process `me`.
fn dial(address: &str, me: usize, deadline: Instant) -> Option<TcpStream> {
    loop {
        if let Ok(mut s) = TcpStream::connect(address)
            && s.set_nodelay(true).is_ok()
            && s.write_all(&(me as u64).to_be_bytes()).is_ok()
        {
            return Some(s);
        }
        if Instant::now() + RETRY > deadline {
            return None;
        }
        std::thread::sleep(RETRY);
    }
}

/// The calls of processes `me + 1 .. n`, each with its index, by `deadline`; `None` when some
/// did not call in time.
fn accept(listener: &TcpListener, me: usize, n: usize, deadline: Instant) -> Option<Vec<(usize, TcpStream)>> {
    listener.set_nonblocking(true).ok()?;
    let mut called: Vec<Option<TcpStream>> = (me + 1..n).map(|_| None).collect();
    while called.iter().any(Option::is_none) {
        match listener.accept() {
            Ok((mut s, _)) => {
                // A caller that is not one of ours (a port scan) is dropped, not waited on.
                let _ = s.set_nonblocking(false);
                let _ = s.set_read_timeout(Some(Duration::from_secs(5)));
                let mut index = [0u8; 8];
                if s.read_exact(&mut index).is_err() {
                    continue;
                }
                let index = u64::from_be_bytes(index) as usize;
                let slot = index.checked_sub(me + 1).and_then(|i| called.get_mut(i));
                if let Some(slot) = slot.filter(|s| s.is_none())
                    && s.set_read_timeout(None).is_ok()
                    && s.set_nodelay(true).is_ok()
                {
                    *slot = Some(s);
                }
            }
            Err(e) if e.kind() == io::ErrorKind::WouldBlock => {
                if Instant::now() > deadline {
                    return None;
                }
                std::thread::sleep(Duration::from_millis(20));
            }
            Err(_) => return None,
        }
    }
    Some(called.into_iter().enumerate().filter_map(|(i, s)| s.map(|s| (me + 1 + i, s))).collect())
}
