//! The search of [`super::explore`] in W worker processes on one machine,
//! over loopback TCP (`lrc verify --workers W`): the prototype of the
//! search past one machine, with the same states, edges, verdicts and
//! counterexamples as the search in one process.
//!
//! The coordinator (`lrc verify`) spawns the workers (`lrc verify-worker`),
//! each of which connects back to it and to every other worker, on
//! 127.0.0.1 only. Worker `owner(hash(key))` owns a state: its key, its
//! parent, its slot in the hash index. The search is breadth first in the
//! in-process search's blocks of the queue, each a synchronous round:
//!
//! 1. every worker expands the states of the block it owns and sends each
//!    successor's key to its owner, tagged with (parent, turn);
//! 2. each owner looks the keys up; the ones it does not know are new, each
//!    with the least tag it came with, and it sends their tags, sorted, to
//!    the coordinator;
//! 3. the coordinator merges the tags: the new states' numbers are their
//!    ranks in tag order after the states already numbered, and it stops
//!    at the state bound before the first parent that finds the store full;
//! 4. the owners store the new states under those numbers and answer every
//!    key they were sent with its number; each worker sends its states'
//!    edges, disconnections and moves past the coordinate limit to the
//!    coordinator, which appends them in state order.
//!
//! A key design decision is that numbering: the sequential search numbers
//! a new state by where it is first found, parent by parent and turn by
//! turn, which is the least (parent, turn) tag it is found with. So the
//! states are numbered exactly as in one process (not merely
//! deterministically), whatever the worker count and the timing of the
//! messages, and every count, edge, verdict, counterexample and the proved
//! depth of a bounded search are the same; `--json` differs in
//! `peak_bytes` alone. Safety and deadlocks come out of the expansion.
//! Progress is computed by the coordinator, on the graph it gathered: the
//! edges as state numbers, the success flags and the level starts, no keys
//! and no index (those stay with the workers), with the same Tarjan pass
//! as in one process. Distributing it needs a distributed strongly
//! connected components pass (ARCHITECTURE.md's design on differential
//! dataflow); gathering the key-less graph keeps it exact and small
//! enough for what two processes on one machine can search. A
//! counterexample's path is rebuilt by asking the owners for the parent
//! and key of its states, one step back at a time.
//!
//! Robustness: every wait has a timeout ([`TIMEOUT`]); a worker that exits
//! or a connection that drops is an internal error (exit 4) naming the
//! worker, a worker that goes silent for [`TIMEOUT`] a solver-style give-up
//! (exit 3); the children are killed and reaped whatever happens.

use std::collections::{HashMap, VecDeque};
use std::io::BufWriter;
use std::net::{Ipv4Addr, SocketAddr, TcpListener, TcpStream};
use std::process::{Child, Command};
use std::sync::mpsc::{channel, Receiver, RecvTimeoutError, Sender};
use std::time::{Duration, Instant};

use hashbrown::hash_table::HashTable;
use rayon::prelude::*;

use crate::diag::{Error, Result};
use crate::lattice::{Pos, World};
use crate::progress::Progress;
use crate::runtime::{Controller, Label};
use crate::sim::Start;

use super::cells::{Cells, NARROW_MODULES, U256};
use super::config::{Config, Space};
use super::counterexample::Recall;
use super::decisions::Decisions;
use super::expand::{Expander, Successor};
use super::explore::{
    graph_bytes, list_after, lists_after_block, path_by, BeyondLimit, Disconnection, Explored, Stop, BLOCK,
};
use super::index::{hash_key, StateIndex};
use super::wire::{read_frame, write_frame, In, Malformed, Out};
use super::{analysis_bytes, check_starts, properties, summarise, Picked, Report, StartReport, VerifySettings};

/// The most worker processes a search may have.
pub const MAX_WORKERS: usize = 64;

/// How long a process waits for a message before it gives up.
pub const TIMEOUT: Duration = Duration::from_secs(120);

/// How a worker names its coordinator.
const COORDINATOR: &str = "the coordinator";

/// How often a waiting coordinator checks that its children still run.
const TICK: Duration = Duration::from_millis(100);

// Message tags. Coordinator to worker:
const SETUP: u8 = 1;
const START: u8 = 2;
const BLOCK_MSG: u8 = 3;
const NUMBERS: u8 = 4;
const QUERY: u8 = 5;
const FINISH: u8 = 6;
const SHUTDOWN: u8 = 7;
// Worker to coordinator:
const HELLO: u8 = 20;
const READY: u8 = 21;
const TAGS: u8 = 22;
const ROWS: u8 = 23;
const ANSWER: u8 = 24;
const FINISHED: u8 = 25;
const WINDOWS: u8 = 26;
// Worker to worker:
const PEER_HELLO: u8 = 40;
const BATCH: u8 = 41;
const REPLY: u8 = 42;

/// The worker that owns a state of hash `hash` among `workers`: the low
/// 32 bits of the hash, scaled. The state index (`StateIndex`) picks a
/// bucket and a tag from the high 32 bits, so the owner's share of the
/// hash does not thin a worker's buckets (owned by bits the index reads,
/// a worker's keys would fill half of its buckets and probe long runs).
fn owner(hash: u64, workers: usize) -> usize {
    (((hash & 0xffff_ffff) * workers as u64) >> 32) as usize
}

/// A tag: the parent's number, the turn's place among its turns, and
/// whether the successor is a success (which does not change the order).
fn tag(parent: u32, turn: usize, success: bool) -> u64 {
    (parent as u64) << 8 | (turn as u64) << 1 | success as u64
}

fn tag_parent(tag: u64) -> u32 {
    (tag >> 8) as u32
}

fn malformed(who: &str, m: Malformed) -> Error {
    Error::internal(format!("{who} sent a malformed message: {}", m.0))
}

/// What a reader thread hands to its process's mailbox.
enum Event {
    Frame(usize, Vec<u8>),
    Closed(usize, String),
}

/// Reads frames from `stream` for ever (until it closes), each as an event
/// from `source`.
fn spawn_reader(source: usize, stream: TcpStream, tx: Sender<Event>) {
    std::thread::spawn(move || {
        let mut r = std::io::BufReader::with_capacity(1 << 16, stream);
        loop {
            match read_frame(&mut r) {
                Ok(Some(f)) => {
                    if tx.send(Event::Frame(source, f)).is_err() {
                        return;
                    }
                }
                Ok(None) => {
                    let _ = tx.send(Event::Closed(source, "it closed the connection".into()));
                    return;
                }
                Err(e) => {
                    let _ = tx.send(Event::Closed(source, format!("the connection failed: {e}")));
                    return;
                }
            }
        }
    });
}

/// The messages of every connection of a process, by source, in order.
struct Mailbox {
    rx: Receiver<Event>,
    waiting: Vec<VecDeque<Vec<u8>>>,
    closed: Vec<Option<String>>,
    names: Vec<String>,
}

impl Mailbox {
    fn new(names: Vec<String>) -> (Mailbox, Sender<Event>) {
        let (tx, rx) = channel();
        let n = names.len();
        (
            Mailbox {
                rx,
                waiting: vec![VecDeque::new(); n],
                closed: vec![None; n],
                names,
            },
            tx,
        )
    }

    /// The next message from `source`; `alive` is called while waiting
    /// (the coordinator checks its children there).
    fn recv(&mut self, source: usize, alive: &mut dyn FnMut() -> Result<()>) -> Result<Vec<u8>> {
        // A worker waits for its coordinator as long as the coordinator
        // runs (its analysis of a large graph may take minutes; if it dies,
        // the connection closes); every other wait is bounded.
        let patient = self.names[source] == COORDINATOR;
        let since = Instant::now();
        loop {
            if let Some(f) = self.waiting[source].pop_front() {
                return Ok(f);
            }
            if let Some(why) = &self.closed[source] {
                return Err(Error::internal(format!(
                    "{} stopped in the middle of the search: {why}",
                    self.names[source]
                )));
            }
            match self.rx.recv_timeout(TICK) {
                Ok(Event::Frame(s, f)) => self.waiting[s].push_back(f),
                Ok(Event::Closed(s, why)) => self.closed[s] = Some(why),
                Err(RecvTimeoutError::Timeout) => {
                    alive()?;
                    if !patient && since.elapsed() > TIMEOUT {
                        return Err(Error::solver(format!(
                            "{} sent nothing for {} s: the search in worker processes gave up",
                            self.names[source],
                            TIMEOUT.as_secs()
                        )));
                    }
                }
                Err(RecvTimeoutError::Disconnected) => {
                    return Err(Error::internal("every connection of the search closed"))
                }
            }
        }
    }

    /// The next message from `source`, which must be a `want`, its payload
    /// after the tag.
    fn expect(
        &mut self,
        source: usize,
        want: u8,
        alive: &mut dyn FnMut() -> Result<()>,
    ) -> Result<Vec<u8>> {
        let f = self.recv(source, alive)?;
        if f[0] != want {
            return Err(Error::internal(format!(
                "{} sent message {} where {want} was due",
                self.names[source], f[0]
            )));
        }
        Ok(f)
    }
}

/// The sending half of a connection.
struct Link {
    name: String,
    out: BufWriter<TcpStream>,
}

impl Link {
    fn new(name: String, stream: &TcpStream) -> Result<Link> {
        let clone = stream
            .try_clone()
            .map_err(|e| Error::internal(format!("{name}: cannot share the connection: {e}")))?;
        Ok(Link {
            name,
            out: BufWriter::with_capacity(1 << 16, clone),
        })
    }

    fn send(&mut self, frame: Vec<u8>) -> Result<()> {
        write_frame(&mut self.out, &frame).map_err(|e| {
            Error::internal(format!(
                "the connection to {} dropped: {e}",
                self.name
            ))
        })
    }
}

fn configure(stream: &TcpStream) -> std::io::Result<()> {
    stream.set_nonblocking(false)?;
    stream.set_nodelay(true)?;
    stream.set_write_timeout(Some(TIMEOUT))
}

/// Accepts one connection on `listener` (non-blocking) within
/// [`TIMEOUT`], calling `alive` while it waits.
fn accept(listener: &TcpListener, alive: &mut dyn FnMut() -> Result<()>) -> Result<TcpStream> {
    let since = Instant::now();
    loop {
        match listener.accept() {
            Ok((stream, _)) => {
                configure(&stream)
                    .map_err(|e| Error::internal(format!("cannot set up a connection: {e}")))?;
                return Ok(stream);
            }
            Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {
                alive()?;
                if since.elapsed() > TIMEOUT {
                    return Err(Error::solver(format!(
                        "a verify worker did not connect within {} s",
                        TIMEOUT.as_secs()
                    )));
                }
                std::thread::sleep(Duration::from_millis(5));
            }
            Err(e) => return Err(Error::internal(format!("cannot accept a connection: {e}"))),
        }
    }
}

/// Reads the first frame of a fresh connection (before its reader thread
/// starts), within [`TIMEOUT`].
fn first_frame(stream: &TcpStream, want: u8, who: &str) -> Result<Vec<u8>> {
    let fail = |e: String| Error::internal(format!("{who}: {e}"));
    stream
        .set_read_timeout(Some(TIMEOUT))
        .map_err(|e| fail(e.to_string()))?;
    let mut r = stream;
    let f = read_frame(&mut r)
        .map_err(|e| fail(e.to_string()))?
        .ok_or_else(|| fail("the connection closed before its first message".into()))?;
    stream.set_read_timeout(None).map_err(|e| fail(e.to_string()))?;
    if f[0] != want {
        return Err(fail(format!("message {} where {want} was due", f[0])));
    }
    Ok(f)
}

/// The worker processes, killed and reaped when dropped (whatever ended
/// the search).
struct Children(Vec<Child>);

impl Children {
    /// An error if a child has exited.
    fn check(&mut self) -> Result<()> {
        let exited: Vec<String> = self
            .0
            .iter_mut()
            .enumerate()
            .filter_map(|(i, c)| {
                let status = c.try_wait().ok()??;
                Some(format!("verify worker {} (pid {}) exited, {status}", i + 1, c.id()))
            })
            .collect();
        if exited.is_empty() {
            Ok(())
        } else {
            Err(Error::internal(format!(
                "a worker process stopped in the middle of the search: {}",
                exited.join("; ")
            )))
        }
    }

    /// Waits for every child to exit (after `SHUTDOWN`), killing the ones
    /// that do not within [`TIMEOUT`].
    fn reap(&mut self) {
        let since = Instant::now();
        for c in &mut self.0 {
            loop {
                match c.try_wait() {
                    Ok(Some(_)) | Err(_) => break,
                    Ok(None) if since.elapsed() > TIMEOUT => {
                        let _ = c.kill();
                        let _ = c.wait();
                        break;
                    }
                    Ok(None) => std::thread::sleep(Duration::from_millis(5)),
                }
            }
        }
    }
}

impl Drop for Children {
    fn drop(&mut self) {
        for c in &mut self.0 {
            if let Ok(None) = c.try_wait() {
                let _ = c.kill();
            }
            let _ = c.wait();
        }
    }
}

/// Verifies `controller` on every start of `starts` as [`super::verify`]
/// does, the search in `workers` worker processes, each started by
/// `command(coordinator)` (the binary: `lrc verify-worker CONTROLLER
/// --connect ADDRESS`; the worker loads the same controller, see
/// [`serve`]).
pub fn verify(
    controller: &dyn Controller,
    starts: &[Start],
    settings: &VerifySettings,
    progress: &dyn Progress,
    workers: usize,
    command: &dyn Fn(SocketAddr) -> Command,
) -> Result<Report> {
    if workers == 0 || workers > MAX_WORKERS {
        return Err(Error::usage(format!(
            "a search in worker processes needs 1 to {MAX_WORKERS} workers, not {workers}"
        )));
    }
    let bar = progress.stage("verify", starts.len() as u64);
    check_starts(starts)?;
    let clock = Instant::now();
    let listener = TcpListener::bind((Ipv4Addr::LOCALHOST, 0))
        .map_err(|e| Error::internal(format!("cannot listen on 127.0.0.1: {e}")))?;
    let addr = listener
        .local_addr()
        .map_err(|e| Error::internal(format!("cannot listen on 127.0.0.1: {e}")))?;
    listener
        .set_nonblocking(true)
        .map_err(|e| Error::internal(format!("cannot listen on 127.0.0.1: {e}")))?;
    let mut children = Children(Vec::new());
    for _ in 0..workers {
        let child = command(addr)
            .spawn()
            .map_err(|e| Error::internal(format!("cannot start a verify worker process: {e}")))?;
        children.0.push(child);
    }
    // Accept every worker; it says its pid (so a worker is named by its
    // process) and the port it listens on for the others.
    let mut pending: Vec<(TcpStream, u32, u32)> = Vec::new();
    while pending.len() < workers {
        let stream = accept(&listener, &mut || children.check())?;
        let f = first_frame(&stream, HELLO, "a verify worker")?;
        let mut i = In::new(&f[1..]);
        let (pid, port) = (|| Ok::<_, Malformed>((i.u32()?, i.u32()?)))()
            .map_err(|m| malformed("a verify worker", m))?;
        pending.push((stream, pid, port));
    }
    // Worker k is the k-th child started.
    let pids: Vec<u32> = children.0.iter().map(Child::id).collect();
    pending.sort_by_key(|p| pids.iter().position(|&q| q == p.1).unwrap_or(usize::MAX));
    let names: Vec<String> = pending
        .iter()
        .enumerate()
        .map(|(k, p)| format!("verify worker {} (pid {})", k + 1, p.1))
        .collect();
    let (mail, tx) = Mailbox::new(names.clone());
    let mut links = Vec::new();
    for (k, (stream, _, _)) in pending.iter().enumerate() {
        links.push(Link::new(names[k].clone(), stream)?);
        let reader = stream
            .try_clone()
            .map_err(|e| Error::internal(format!("{}: {e}", names[k])))?;
        spawn_reader(k, reader, tx.clone());
    }
    drop(tx);
    let ports: Vec<u32> = pending.iter().map(|p| p.2).collect();
    for (k, link) in links.iter_mut().enumerate() {
        let mut out = Out::new(SETUP);
        out.u32(k as u32).u32(workers as u32);
        for &p in &ports {
            out.u32(p);
        }
        link.send(out.finish())?;
    }
    let mut coordinator = Coordinator {
        links,
        mail,
        children,
    };
    for k in 0..workers {
        coordinator.expect(k, READY)?;
    }
    let mut reports = Vec::new();
    for start in starts {
        let started = Instant::now();
        let mut r = if start.world.modules().len() <= NARROW_MODULES {
            coordinator.search::<u128>(controller, start, settings)?
        } else {
            coordinator.search::<U256>(controller, start, settings)?
        };
        r.seconds = started.elapsed().as_secs_f64();
        reports.push(r);
        bar.inc(1);
    }
    // The windows decided, the union of every worker's.
    let mut windows: Vec<u64> = Vec::new();
    for (k, name) in names.iter().enumerate() {
        coordinator.links[k].send(Out::new(SHUTDOWN).finish())?;
        let f = coordinator.expect(k, WINDOWS)?;
        let mut i = In::new(&f[1..]);
        let n = i.count(8).map_err(|m| malformed(name, m))?;
        for _ in 0..n {
            windows.push(i.u64().map_err(|m| malformed(name, m))?);
        }
    }
    windows.sort_unstable();
    windows.dedup();
    coordinator.children.reap();
    Ok(Report {
        starts: reports,
        settings: settings.clone(),
        windows: windows.len(),
        seconds: clock.elapsed().as_secs_f64(),
    })
}

/// The coordinator's side of the connections.
struct Coordinator {
    links: Vec<Link>,
    mail: Mailbox,
    children: Children,
}

/// What the workers' answers to one block say about one worker.
#[derive(Default)]
struct WorkerRows {
    states: Vec<u32>,
    ends: Vec<usize>,
    targets: Vec<u32>,
    disconnections: Vec<Disconnection>,
    beyond: Vec<BeyondLimit>,
}

impl Coordinator {
    fn expect(&mut self, k: usize, want: u8) -> Result<Vec<u8>> {
        let children = &mut self.children;
        self.mail.expect(k, want, &mut || children.check()).map_err(|e| {
            // A dropped connection is most often a worker that died: say
            // which, and how, once its exit is seen.
            if matches!(e, Error::Internal(_)) {
                for _ in 0..20 {
                    if let Err(died) = children.check() {
                        return died;
                    }
                    std::thread::sleep(Duration::from_millis(10));
                }
            }
            e
        })
    }

    fn broadcast(&mut self, frame: Vec<u8>) -> Result<()> {
        for link in &mut self.links {
            link.send(frame.clone())?;
        }
        Ok(())
    }

    /// One start's search, analysis and counterexamples.
    fn search<B: Cells>(
        &mut self,
        controller: &dyn Controller,
        start: &Start,
        settings: &VerifySettings,
    ) -> Result<StartReport> {
        let workers = self.links.len();
        let mut out = Out::new(START);
        out.u8(start.world.has_floor() as u8).u32(start.goal_dx);
        let modules: Vec<Pos> = start.world.modules().iter().copied().collect();
        out.u32(modules.len() as u32);
        for p in &modules {
            out.i32(p.x).i32(p.y);
        }
        out.u32(start.world.obstacles().len() as u32);
        for p in start.world.obstacles() {
            out.i32(p.x).i32(p.y);
        }
        self.broadcast(out.finish())?;
        let goal_sum = Config::<B>::encode(&modules)
            .ok()
            .and_then(|c| c.key().map(|_| c.goal_sum(start.goal_dx)))
            .ok_or_else(|| Error::internal("check_starts let a start that does not encode through"))?;
        // The graph without keys or parents (those stay with the workers).
        let mut ex: Explored<()> = Explored {
            parent: Vec::new(),
            ..Explored::new(Space::of(&start.world), (), goal_sum, start.goal_dx)
        };
        let most_turns = modules.len();
        let mut reserve = vec![0u64; workers];
        let mut worker_peak = vec![0u64; workers];
        while ex.expanded < ex.states.len() {
            if ex.states.len() >= settings.max_states() {
                ex.stop = Some(Stop::States);
                break;
            }
            let lo = ex.expanded;
            let room = settings.max_states() - ex.states.len();
            let hi = ex.states.len().min(lo + BLOCK.min(room.max(1)));
            let projected = lists_after_block(&ex, hi - lo, most_turns) + reserve.iter().sum::<u64>();
            if projected > settings.max_memory() {
                ex.stop = Some(Stop::Memory);
                break;
            }
            let mut out = Out::new(BLOCK_MSG);
            out.u32(lo as u32).u32(hi as u32);
            self.broadcast(out.finish())?;
            // The new states' tags, merged: their order is their numbering.
            let mut tags: Vec<(u64, u32)> = Vec::new();
            for k in 0..workers {
                let f = self.expect(k, TAGS)?;
                let mut i = In::new(&f[1..]);
                let who = self.mail.names[k].clone();
                let n = i.count(8).map_err(|m| malformed(&who, m))?;
                tags.reserve(n);
                for _ in 0..n {
                    tags.push((i.u64().map_err(|m| malformed(&who, m))?, k as u32));
                }
            }
            tags.sort_unstable();
            let len0 = ex.states.len();
            let mut cut = hi;
            let mut kept = 0;
            for s in lo..hi {
                while kept < tags.len() && (tag_parent(tags[kept].0) as usize) < s {
                    kept += 1;
                }
                if len0 + kept >= settings.max_states() {
                    cut = s;
                    break;
                }
            }
            if cut == hi {
                kept = tags.len();
            }
            let mut numbers: Vec<Vec<u32>> = vec![Vec::new(); workers];
            let mut depth = ex.depth(lo as u32);
            for (r, &(t, k)) in tags[..kept].iter().enumerate() {
                let next = (len0 + r) as u32;
                let parent = tag_parent(t);
                while depth + 1 < ex.levels.len() && ex.levels[depth + 1] <= parent {
                    depth += 1;
                }
                if ex.levels.len() == depth + 1 {
                    ex.levels.push(next);
                }
                ex.states.push(());
                ex.success.push(t & 1 == 1);
                numbers[k as usize].push(next);
            }
            for (k, link) in self.links.iter_mut().enumerate() {
                let mut out = Out::new(NUMBERS);
                out.u32(cut as u32).u32(numbers[k].len() as u32);
                for &n in &numbers[k] {
                    out.u32(n);
                }
                link.send(out.finish())?;
            }
            // Every worker's rows, merged in state order.
            let mut rows: Vec<WorkerRows> = Vec::with_capacity(workers);
            for k in 0..workers {
                let f = self.expect(k, ROWS)?;
                let who = self.mail.names[k].clone();
                let (r, held_reserve, peak) =
                    read_rows(&f[1..], cut as u32).map_err(|m| malformed(&who, m))?;
                reserve[k] = held_reserve;
                worker_peak[k] = worker_peak[k].max(peak);
                rows.push(r);
            }
            let mut at = vec![0usize; workers];
            for s in lo..cut {
                let k = (0..workers)
                    .find(|&k| rows[k].states.get(at[k]) == Some(&(s as u32)))
                    .ok_or_else(|| Error::internal(format!("no verify worker sent the edges of state {s}")))?;
                let r = &rows[k];
                let from = if at[k] == 0 { 0 } else { r.ends[at[k] - 1] };
                ex.targets.extend_from_slice(&r.targets[from..r.ends[at[k]]]);
                ex.offsets.push(ex.targets.len() as u32);
                at[k] += 1;
            }
            if (0..workers).any(|k| at[k] != rows[k].states.len()) {
                return Err(Error::internal("a verify worker sent edges of states outside its block"));
            }
            let mut disconnections: Vec<Disconnection> =
                rows.iter_mut().flat_map(|r| r.disconnections.drain(..)).collect();
            disconnections.sort_by_key(|d| d.state);
            ex.disconnections.extend(disconnections);
            let mut beyond: Vec<BeyondLimit> = rows.iter_mut().flat_map(|r| r.beyond.drain(..)).collect();
            beyond.sort_by_key(|b| b.state);
            ex.beyond_limit.extend(beyond);
            ex.expanded = cut;
            ex.store_bytes = ex.store_bytes.max(graph_bytes(&ex));
            if cut < hi {
                ex.stop = Some(Stop::States);
                break;
            }
        }
        ex.graph_bytes = graph_bytes(&ex);
        let props = properties(&ex);
        let picked = Picked::of(&ex, &props, settings.counterexamples());
        let fetched = self.fetch::<B>(&ex, picked.states())?;
        for (k, peak) in worker_peak.iter_mut().enumerate() {
            self.links[k].send(Out::new(FINISH).finish())?;
            let f = self.expect(k, FINISHED)?;
            let who = self.mail.names[k].clone();
            let mut i = In::new(&f[1..]);
            *peak = (*peak).max(i.u64().map_err(|m| malformed(&who, m))?);
        }
        let own = ex
            .store_bytes
            .max(ex.graph_bytes + analysis_bytes(ex.states.len()) + props.stack_bytes);
        let mut process_peak_bytes = vec![own];
        process_peak_bytes.extend(&worker_peak);
        let mut report = summarise(
            &ex,
            &props,
            &picked,
            &fetched,
            controller,
            start,
            process_peak_bytes.iter().sum(),
        );
        report.process_peak_bytes = process_peak_bytes;
        Ok(report)
    }

    /// The keys and parents of `states` and of every state on their paths
    /// from the start, asked from their owners one step back at a time.
    fn fetch<B: Cells>(&mut self, ex: &Explored<()>, mut want: Vec<u32>) -> Result<Fetched<B>> {
        let mut got = Fetched {
            space: ex.space.clone(),
            goal_dx: ex.goal_dx,
            keys: HashMap::new(),
            parents: HashMap::new(),
        };
        while !want.is_empty() {
            let mut out = Out::new(QUERY);
            out.u32(want.len() as u32);
            for &s in &want {
                out.u32(s);
            }
            self.broadcast(out.finish())?;
            for k in 0..self.links.len() {
                let f = self.expect(k, ANSWER)?;
                let who = self.mail.names[k].clone();
                let mut i = In::new(&f[1..]);
                let n = i.count(8).map_err(|m| malformed(&who, m))?;
                for _ in 0..n {
                    let (s, key, parent) = (|| Ok::<_, Malformed>((i.u32()?, i.key::<B>()?, i.u32()?)))()
                        .map_err(|m| malformed(&who, m))?;
                    got.keys.insert(s, key);
                    got.parents.insert(s, parent);
                }
            }
            let mut next = Vec::new();
            for &s in &want {
                let parent = *got
                    .parents
                    .get(&s)
                    .ok_or_else(|| Error::internal(format!("no verify worker owns state {s}")))?;
                if parent != u32::MAX && !got.parents.contains_key(&parent) {
                    next.push(parent);
                }
            }
            next.sort_unstable();
            next.dedup();
            want = next;
        }
        Ok(got)
    }
}

/// Parses a worker's `ROWS` (after the tag): its rows, the memory it
/// reserves for the next block and its peak so far.
fn read_rows(payload: &[u8], cut: u32) -> Result<(WorkerRows, u64, u64), Malformed> {
    let mut i = In::new(payload);
    let reserve = i.u64()?;
    let peak = i.u64()?;
    let mut r = WorkerRows::default();
    let n = i.count(5)?;
    for _ in 0..n {
        let state = i.u32()?;
        let edges = i.u8()? as usize;
        if state >= cut {
            return Err(Malformed("a row past the block's cut"));
        }
        r.states.push(state);
        for _ in 0..edges {
            r.targets.push(i.u32()?);
        }
        r.ends.push(r.targets.len());
    }
    for beyond in [false, true] {
        let n = i.count(13)?;
        for _ in 0..n {
            let state = i.u32()?;
            let from = Pos::new(i.i32()?, i.i32()?);
            let dir = Label::from_index(i.u8()?).ok_or(Malformed("a bad direction"))?;
            if beyond {
                r.beyond.push(BeyondLimit { state, from, dir });
            } else {
                r.disconnections.push(Disconnection { state, from, dir });
            }
        }
    }
    i.end()?;
    Ok((r, reserve, peak))
}

/// The few states a start's counterexamples need, fetched from their
/// owners.
struct Fetched<B> {
    space: Space,
    goal_dx: u32,
    keys: HashMap<u32, B>,
    parents: HashMap<u32, u32>,
}

impl<B: Cells> Recall for Fetched<B> {
    fn path_to(&self, i: u32) -> Vec<u32> {
        path_by(i, |s| self.parents[&s])
    }
    fn world(&self, i: u32) -> World {
        Config::from_key(self.keys[&i]).world(&self.space)
    }
    fn goal_dx(&self) -> u32 {
        self.goal_dx
    }
}

/// A worker's process: connects to the coordinator at `coordinator`, then
/// to every other worker, and serves searches until told to stop.
/// `controller` must be the coordinator's (the binary loads it from the
/// same argument). `on_block(n)` is called as the n-th block (from 1)
/// begins: the binary's hook for its fault-injection test.
pub fn serve(
    controller: &dyn Controller,
    coordinator: SocketAddr,
    on_block: &mut dyn FnMut(u64),
) -> Result<()> {
    let fail = |e: std::io::Error| Error::internal(format!("verify worker: {e}"));
    let listener = TcpListener::bind((Ipv4Addr::LOCALHOST, 0)).map_err(fail)?;
    let port = listener.local_addr().map_err(fail)?.port();
    listener.set_nonblocking(true).map_err(fail)?;
    let to_coordinator = TcpStream::connect_timeout(&coordinator, TIMEOUT).map_err(fail)?;
    configure(&to_coordinator).map_err(fail)?;
    let mut up = Link::new(COORDINATOR.into(), &to_coordinator)?;
    let mut out = Out::new(HELLO);
    out.u32(std::process::id()).u32(port as u32);
    up.send(out.finish())?;
    let f = first_frame(&to_coordinator, SETUP, "the coordinator")?;
    let mut i = In::new(&f[1..]);
    let bad = |m| malformed("the coordinator", m);
    let index = i.u32().map_err(bad)? as usize;
    let workers = i.count(4).map_err(bad)?;
    if index >= workers || workers > MAX_WORKERS {
        return Err(Error::internal("the coordinator sent a bad worker index"));
    }
    let mut ports = Vec::with_capacity(workers);
    for _ in 0..workers {
        ports.push(i.u32().map_err(bad)? as u16);
    }
    // Source 0 is the coordinator, source 1 + j worker j.
    let mut names = vec![COORDINATOR.to_string()];
    names.extend((0..workers).map(|j| format!("verify worker {}", j + 1)));
    let (mail, tx) = Mailbox::new(names.clone());
    spawn_reader(0, to_coordinator.try_clone().map_err(fail)?, tx.clone());
    let mut peers: Vec<Option<Link>> = (0..workers).map(|_| None).collect();
    for (j, &p) in ports.iter().enumerate() {
        if j == index {
            continue;
        }
        let s = TcpStream::connect_timeout(&SocketAddr::from((Ipv4Addr::LOCALHOST, p)), TIMEOUT)
            .map_err(fail)?;
        configure(&s).map_err(fail)?;
        let mut link = Link::new(names[1 + j].clone(), &s)?;
        let mut out = Out::new(PEER_HELLO);
        out.u32(index as u32);
        link.send(out.finish())?;
        peers[j] = Some(link);
    }
    for _ in 1..workers {
        let s = accept(&listener, &mut || Ok(()))?;
        let f = first_frame(&s, PEER_HELLO, "a verify worker")?;
        let j = In::new(&f[1..]).u32().map_err(|m| malformed("a verify worker", m))? as usize;
        if j >= workers || j == index {
            return Err(Error::internal("a verify worker sent a bad index"));
        }
        spawn_reader(1 + j, s, tx.clone());
    }
    drop(tx);
    up.send(Out::new(READY).finish())?;
    let mut w = Worker {
        index,
        workers,
        up,
        peers,
        mail,
        blocks: 0,
    };
    let decisions = Decisions::new(controller);
    loop {
        let f = w.next_order()?;
        match f[0] {
            START => {
                let (start, goal_dx) = read_start(&f[1..]).map_err(bad)?;
                if start.modules().len() <= NARROW_MODULES {
                    w.search::<u128>(&decisions, &start, goal_dx, on_block)?;
                } else {
                    w.search::<U256>(&decisions, &start, goal_dx, on_block)?;
                }
            }
            SHUTDOWN => {
                let windows = decisions.windows();
                let mut out = Out::new(WINDOWS);
                out.reserve(8 * windows.len() + 4);
                out.u32(windows.len() as u32);
                for k in windows {
                    out.u64(k);
                }
                w.up.send(out.finish())?;
                return Ok(());
            }
            t => return Err(Error::internal(format!("the coordinator sent message {t} between starts"))),
        }
    }
}

/// A `START` message's world and goal distance.
fn read_start(payload: &[u8]) -> Result<(World, u32), Malformed> {
    let mut i = In::new(payload);
    let floor = i.u8()? == 1;
    let goal_dx = i.u32()?;
    let cells = |i: &mut In| -> Result<Vec<Pos>, Malformed> {
        let n = i.count(8)?;
        (0..n).map(|_| Ok(Pos::new(i.i32()?, i.i32()?))).collect()
    };
    let modules = cells(&mut i)?;
    let obstacles = cells(&mut i)?;
    i.end()?;
    let world =
        World::new(floor, modules, obstacles).map_err(|_| Malformed("a start world that is not one"))?;
    Ok((world, goal_dx))
}

/// A worker's side of the connections.
struct Worker {
    index: usize,
    workers: usize,
    up: Link,
    /// The link to each other worker (`None` at this worker's index).
    peers: Vec<Option<Link>>,
    mail: Mailbox,
    blocks: u64,
}

/// A worker's share of one start's store.
struct Store<B> {
    keys: Vec<B>,
    /// Each state's number, increasing (states are stored in the order
    /// numbered).
    numbers: Vec<u32>,
    parents: Vec<u32>,
    /// Positions in the lists, hashed by key.
    index: StateIndex,
    peak: u64,
}

impl<B: Cells> Store<B> {
    fn held(&self) -> u64 {
        (self.keys.len() * std::mem::size_of::<B>() + self.numbers.len() * 8) as u64
            + self.index.allocation_size() as u64
    }

    /// What the store may hold, counted high, after `add` more states.
    fn reserve(&self, add: usize) -> u64 {
        list_after(self.keys.len(), self.keys.capacity(), add, std::mem::size_of::<B>())
            + list_after(self.numbers.len(), self.numbers.capacity(), add, 4)
            + list_after(self.parents.len(), self.parents.capacity(), add, 4)
            + self.index.bytes_after(add)
    }

    fn find(&self, key: B, hash: u64) -> Option<u32> {
        self.index
            .find(hash, |at| self.keys[at as usize] == key)
            .map(|at| self.numbers[at as usize])
    }

    fn push(&mut self, key: B, hash: u64, number: u32, parent: u32) {
        let at = self.keys.len() as u32;
        self.keys.push(key);
        self.numbers.push(number);
        self.parents.push(parent);
        let stored = self.index.insert_new(hash);
        debug_assert_eq!(stored, at);
    }
}

impl Worker {
    fn next_order(&mut self) -> Result<Vec<u8>> {
        self.mail.recv(0, &mut || Ok(()))
    }

    fn expect_coordinator(&mut self, want: u8) -> Result<Vec<u8>> {
        self.mail.expect(0, want, &mut || Ok(()))
    }

    /// Sends one frame built by `frame(j)` to every other worker j.
    fn send_peers(&mut self, mut frame: impl FnMut(usize) -> Vec<u8>) -> Result<()> {
        for (j, link) in self.peers.iter_mut().enumerate() {
            if let Some(link) = link {
                link.send(frame(j))?;
            }
        }
        Ok(())
    }

    /// One start: blocks, queries, until `FINISH`.
    fn search<B: Cells>(
        &mut self,
        decisions: &Decisions,
        start: &World,
        goal_dx: u32,
        on_block: &mut dyn FnMut(u64),
    ) -> Result<()> {
        let bad = |m| malformed("the coordinator", m);
        let space = Space::of(start);
        let modules: Vec<Pos> = start.modules().iter().copied().collect();
        let (first, goal_sum) = Config::<B>::encode(&modules)
            .ok()
            .and_then(|c| Some((c.key()?, c.goal_sum(goal_dx))))
            .ok_or_else(|| Error::internal("the coordinator sent a start that does not encode"))?;
        let mut store = Store {
            keys: Vec::new(),
            numbers: Vec::new(),
            parents: Vec::new(),
            index: StateIndex::new(),
            peak: 0,
        };
        let first_hash = hash_key(first);
        if owner(first_hash, self.workers) == self.index {
            store.push(first, first_hash, 0, u32::MAX);
        }
        let most = BLOCK * modules.len();
        loop {
            let f = self.next_order()?;
            let mut i = In::new(&f[1..]);
            match f[0] {
                BLOCK_MSG => {
                    let lo = i.u32().map_err(bad)?;
                    let hi = i.u32().map_err(bad)?;
                    self.blocks += 1;
                    on_block(self.blocks);
                    self.block(decisions, &space, goal_sum, &mut store, lo, hi, most)?;
                }
                QUERY => {
                    let n = i.count(4).map_err(bad)?;
                    let mut out = Out::new(ANSWER);
                    let mut answers = Vec::new();
                    for _ in 0..n {
                        let s = i.u32().map_err(bad)?;
                        if let Ok(at) = store.numbers.binary_search(&s) {
                            answers.push((s, store.keys[at], store.parents[at]));
                        }
                    }
                    out.u32(answers.len() as u32);
                    for (s, key, parent) in answers {
                        out.u32(s).key(key).u32(parent);
                    }
                    self.up.send(out.finish())?;
                }
                FINISH => {
                    let mut out = Out::new(FINISHED);
                    out.u64(store.peak.max(store.held()));
                    self.up.send(out.finish())?;
                    return Ok(());
                }
                t => return Err(Error::internal(format!("the coordinator sent message {t} in a search"))),
            }
        }
    }

    /// One block of the queue: states numbered `lo..hi`.
    #[allow(clippy::too_many_arguments)]
    fn block<B: Cells>(
        &mut self,
        decisions: &Decisions,
        space: &Space,
        goal_sum: i64,
        store: &mut Store<B>,
        lo: u32,
        hi: u32,
        most: usize,
    ) -> Result<()> {
        let w = self.workers;
        let a = store.numbers.partition_point(|&n| n < lo);
        let b = store.numbers.partition_point(|&n| n < hi);
        // 1. Expand this worker's states of the block.
        let expander = Expander::new(space, goal_sum);
        let expand = |range: std::ops::Range<usize>| {
            decisions.with_front(|front| {
                let mut found = Vec::with_capacity(range.len() * 4);
                let mut ends = Vec::with_capacity(range.len());
                for s in range {
                    expander.expand(front, store.keys[s], &mut found);
                    ends.push(found.len());
                }
                (found, ends)
            })
        };
        let results: Vec<(Vec<Successor<B>>, Vec<usize>)> = (a..b)
            .step_by(256)
            .collect::<Vec<_>>()
            .into_par_iter()
            .map(|x| expand(x..(x + 256).min(b)))
            .collect();
        // The batch for each owner, and per move where its answer will be.
        let mut batches: Vec<Vec<(B, u64, u64)>> = vec![Vec::new(); w];
        let mut pending: Vec<(u8, u32)> = Vec::new();
        let mut row_ends: Vec<usize> = Vec::with_capacity(b - a);
        let mut disconnections = Vec::new();
        let mut beyond = Vec::new();
        let mut s = a;
        for (found, ends) in &results {
            let mut at = 0;
            for &end in ends {
                let number = store.numbers[s];
                for (turn, f) in found[at..end].iter().enumerate() {
                    match *f {
                        Successor::Move { key, hash, success } => {
                            let o = owner(hash, w);
                            pending.push((o as u8, batches[o].len() as u32));
                            batches[o].push((key, hash, tag(number, turn, success)));
                        }
                        Successor::Disconnects { from, dir } => {
                            disconnections.push(Disconnection { state: number, from, dir })
                        }
                        Successor::BeyondLimit { from, dir } => {
                            beyond.push(BeyondLimit { state: number, from, dir })
                        }
                    }
                }
                row_ends.push(pending.len());
                at = end;
                s += 1;
            }
        }
        drop(results);
        self.send_peers(|j| {
            let mut out = Out::new(BATCH);
            out.reserve(batches[j].len() * (8 * B::WORDS + 8) + 4);
            out.u32(batches[j].len() as u32);
            for &(key, _, t) in &batches[j] {
                out.key(key).u64(t);
            }
            out.finish()
        })?;
        // 2. Look up what every worker sent here; keep the new keys with
        // their least tag.
        const NEW: u32 = 1 << 31;
        let mut fresh: Vec<(B, u64, u64)> = Vec::new();
        let mut fresh_index: HashTable<u32> = HashTable::new();
        let mut refs: Vec<Vec<u32>> = vec![Vec::new(); w];
        for j in 0..w {
            let incoming: Vec<(B, u64, u64)> = if j == self.index {
                std::mem::take(&mut batches[j])
            } else {
                let f = self.mail.expect(1 + j, BATCH, &mut || Ok(()))?;
                let who = self.mail.names[1 + j].clone();
                let mut i = In::new(&f[1..]);
                let n = i.count(8 * B::WORDS + 8).map_err(|m| malformed(&who, m))?;
                let mut v = Vec::with_capacity(n);
                for _ in 0..n {
                    let key = i.key::<B>().map_err(|m| malformed(&who, m))?;
                    let t = i.u64().map_err(|m| malformed(&who, m))?;
                    v.push((key, hash_key(key), t));
                }
                v
            };
            let r = &mut refs[j];
            r.reserve(incoming.len());
            for (key, hash, t) in incoming {
                if let Some(n) = store.find(key, hash) {
                    r.push(n);
                    continue;
                }
                let fresh_ref = &fresh;
                let at = match fresh_index.find(hash, |&f| fresh_ref[f as usize].0 == key) {
                    Some(&f) => {
                        let e = &mut fresh[f as usize];
                        e.2 = e.2.min(t);
                        f
                    }
                    None => {
                        let f = fresh.len() as u32;
                        fresh.push((key, hash, t));
                        let fresh_ref = &fresh;
                        fresh_index.insert_unique(hash, f, |&g| fresh_ref[g as usize].1);
                        f
                    }
                };
                r.push(NEW | at);
            }
        }
        drop(fresh_index);
        let mut order: Vec<u32> = (0..fresh.len() as u32).collect();
        order.sort_unstable_by_key(|&f| fresh[f as usize].2);
        let mut out = Out::new(TAGS);
        out.reserve(8 * order.len() + 4);
        out.u32(order.len() as u32);
        for &f in &order {
            out.u64(fresh[f as usize].2);
        }
        self.up.send(out.finish())?;
        // 3. The coordinator's numbers for the new states kept.
        let f = self.expect_coordinator(NUMBERS)?;
        let bad = |m| malformed("the coordinator", m);
        let mut i = In::new(&f[1..]);
        let cut = i.u32().map_err(bad)?;
        let kept = i.count(4).map_err(bad)?;
        if kept > order.len() {
            return Err(Error::internal("the coordinator numbered more states than were new"));
        }
        let mut rank = vec![u32::MAX; fresh.len()];
        let table_before = store.index.allocation_size() as u64;
        for &fi in order.iter().take(kept) {
            let number = i.u32().map_err(bad)?;
            let (key, hash, t) = fresh[fi as usize];
            store.push(key, hash, number, tag_parent(t));
            rank[fi as usize] = number;
        }
        let grown = store.index.allocation_size() as u64 != table_before;
        store.peak = store
            .peak
            .max(store.held() + if grown { table_before } else { 0 });
        let resolve = |r: u32| if r & NEW != 0 { rank[(r & !NEW) as usize] } else { r };
        // 4. Answer every key with its number; learn the numbers of this
        // worker's successors.
        let me = self.index;
        self.send_peers(|j| {
            let mut out = Out::new(REPLY);
            out.reserve(4 * refs[j].len() + 4);
            out.u32(refs[j].len() as u32);
            for &r in &refs[j] {
                out.u32(resolve(r));
            }
            out.finish()
        })?;
        let mut replies: Vec<Vec<u32>> = vec![Vec::new(); w];
        for j in 0..w {
            if j == me {
                replies[j] = refs[j].iter().map(|&r| resolve(r)).collect();
                continue;
            }
            let f = self.mail.expect(1 + j, REPLY, &mut || Ok(()))?;
            let who = self.mail.names[1 + j].clone();
            let mut i = In::new(&f[1..]);
            let n = i.count(4).map_err(|m| malformed(&who, m))?;
            let mut v = Vec::with_capacity(n);
            for _ in 0..n {
                v.push(i.u32().map_err(|m| malformed(&who, m))?);
            }
            replies[j] = v;
        }
        // 5. This worker's rows of the block before the cut.
        let mut out = Out::new(ROWS);
        out.u64(store.reserve(most)).u64(store.peak);
        let rows = store.numbers[a..b].iter().take_while(|&&n| n < cut).count();
        out.reserve(rows * 5 + pending.len() * 4);
        out.u32(rows as u32);
        let mut from = 0;
        for (k, &end) in row_ends.iter().enumerate().take(rows) {
            out.u32(store.numbers[a + k]).u8((end - from) as u8);
            for &(o, at) in &pending[from..end] {
                let n = *replies[o as usize]
                    .get(at as usize)
                    .ok_or_else(|| Error::internal("a verify worker answered fewer keys than it was sent"))?;
                out.u32(n);
            }
            from = end;
        }
        let before_cut = |state: u32| state < cut;
        let d: Vec<&Disconnection> = disconnections.iter().filter(|d| before_cut(d.state)).collect();
        out.u32(d.len() as u32);
        for d in d {
            out.u32(d.state).i32(d.from.x).i32(d.from.y).u8(d.dir.index());
        }
        let bl: Vec<&BeyondLimit> = beyond.iter().filter(|b| before_cut(b.state)).collect();
        out.u32(bl.len() as u32);
        for b in bl {
            out.u32(b.state).i32(b.from.x).i32(b.from.y).u8(b.dir.index());
        }
        self.up.send(out.finish())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn owners_share_the_states_out_evenly() {
        for workers in [1, 2, 3, 7] {
            let mut count = vec![0usize; workers];
            for k in 0..30_000u128 {
                let o = owner(hash_key(k << 40 | 0x1_0000_0005), workers);
                count[o] += 1;
            }
            let fair = 30_000 / workers;
            for &c in &count {
                assert!(c * 10 > fair * 9 && c * 10 < fair * 11, "{workers}: {count:?}");
            }
        }
    }

    #[test]
    fn tags_order_by_parent_then_turn() {
        assert!(tag(3, 27, true) < tag(4, 0, false));
        assert!(tag(3, 1, true) < tag(3, 2, false));
        assert_eq!(tag_parent(tag(u32::MAX >> 1, 27, true)), u32::MAX >> 1);
    }
}
