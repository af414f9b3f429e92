//! Every worker's records to every worker, a round at a time: the exchange both distributed
//! searches end their rounds with (the kernel count's tallies, the hunt's bests).

use std::cell::RefCell;
use std::rc::Rc;
use std::sync::Arc;

use timely::dataflow::channels::pact::Exchange;
use timely::dataflow::operators::Input;
use timely::dataflow::{InputHandle, ProbeHandle};
use timely::worker::Worker;

use crate::network::Links;

/// An input of records `D` at round numbers.
pub(crate) type In<D> = InputHandle<u64, timely::container::CapacityContainerBuilder<Vec<D>>>;

/// Records as they arrive, each with its round.
pub(crate) type Arrived<D> = Rc<RefCell<Vec<(u64, D)>>>;

/// A record on its way to worker `dest`.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
struct Addressed<D> {
    dest: u64,
    record: D,
}

/// One worker's end of the all-to-all exchange of records `D`.
pub(crate) struct Gather<D: timely::ExchangeData + Clone> {
    input: In<Addressed<D>>,
    buffer: Arrived<Addressed<D>>,
    probe: ProbeHandle<u64>,
    round: u64,
    peers: u64,
    links: Arc<Links>,
}

impl<D: timely::ExchangeData + Clone> Gather<D> {
    /// Builds the exchange's dataflow on `worker` (every worker must build the same ones, in the
    /// same order).
    pub(crate) fn new(worker: &mut Worker, links: &Arc<Links>) -> Gather<D> {
        let mut input: In<Addressed<D>> = InputHandle::new();
        let buffer: Arrived<Addressed<D>> = Rc::default();
        let probe = ProbeHandle::new();
        worker.dataflow::<u64, _, _>(|scope| {
            let stream = scope.input_from(&mut input).container::<Vec<_>>();
            collect(stream, Exchange::new(|a: &Addressed<D>| a.dest), &buffer, &probe);
        });
        Gather { input, buffer, probe, round: 0, peers: worker.peers() as u64, links: links.clone() }
    }

    /// Sends `records` to every worker and returns what every worker sent this round (this
    /// one's included), in the order they arrived: callers sort or sum. `None` when a
    /// connection to another process broke meanwhile (see [`wait`]).
    pub(crate) fn exchange(&mut self, worker: &mut Worker, records: Vec<D>) -> Option<Vec<D>> {
        for dest in 0..self.peers {
            for record in &records {
                self.input.send(Addressed { dest, record: record.clone() });
            }
        }
        self.round += 1;
        self.input.advance_to(self.round);
        wait(worker, &self.links, || self.probe.less_than(self.input.time()))?;
        Some(take_round(&self.buffer, self.round - 1).into_iter().map(|a| a.record).collect())
    }
}

/// Steps `worker` while `pending`; `None`, with the worker's dataflows dropped so that it can
/// end, as soon as a connection to another process has broken (nothing more will come from it;
/// checked before `pending`, so `|| false` is a check alone).
pub(crate) fn wait(worker: &mut Worker, links: &Links, mut pending: impl FnMut() -> bool) -> Option<()> {
    loop {
        if links.is_lost() {
            for dataflow in worker.installed_dataflows() {
                worker.drop_dataflow(dataflow);
            }
            return None;
        }
        if !pending() {
            return Some(());
        }
        worker.step();
    }
}

/// Sends `stream` through `pact` into `buffer`, each record with its round, and makes `probe`
/// pass a round only once this worker holds every record of it. (A probe before the exchange
/// would pass while records are still in flight.)
pub(crate) fn collect<'scope, D: timely::ExchangeData, P>(
    stream: timely::dataflow::Stream<'scope, u64, Vec<D>>,
    pact: P,
    buffer: &Arrived<D>,
    probe: &ProbeHandle<u64>,
) where
    P: timely::dataflow::channels::pact::ParallelizationContract<u64, Vec<D>>,
{
    use timely::dataflow::operators::Probe;
    use timely::dataflow::operators::generic::operator::Operator;
    let sink = buffer.clone();
    stream
        .unary::<timely::container::CapacityContainerBuilder<Vec<()>>, _, _, _>(pact, "collect", move |_, _| {
            move |input, _output| {
                input.for_each(|cap, data| {
                    let t = cap.least().copied().unwrap_or(0);
                    sink.borrow_mut().extend(data.drain(..).map(|d| (t, d)));
                });
            }
        })
        .probe_with(probe);
}

/// The records of `round` that arrived, leaving later ones for their round.
fn take_round<D>(buffer: &Arrived<D>, round: u64) -> Vec<D> {
    let mut all = buffer.borrow_mut();
    let (now, later): (Vec<_>, Vec<_>) = std::mem::take(&mut *all).into_iter().partition(|(t, _)| *t == round);
    *all = later;
    now.into_iter().map(|(_, d)| d).collect()
}
