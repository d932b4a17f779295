//! Deterministic data parallelism: work is cut into chunks of a fixed size that does not
//! depend on the machine, each chunk is processed independently, and results come back in
//! chunk order, so any reduction over them is the same whatever the thread count.

use std::ops::Range;

/// Rows per chunk for the training passes.
pub const CHUNK: usize = 1024;

/// Worker threads to use: the machine's parallelism, at most 8.
pub fn threads() -> usize {
    std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(8)
}

/// Applies `f` to every chunk of `0..n` (chunk index and row range) and returns the
/// results in chunk order.
pub fn map_chunks<T: Send>(
    n: usize,
    chunk: usize,
    f: impl Fn(usize, Range<usize>) -> T + Sync,
) -> Vec<T> {
    map_chunks_on(threads(), n, chunk, f)
}

/// [`map_chunks`] on at most `threads` threads (1: on the calling thread), for a caller
/// that was given its share of the machine (a worker of a distributed run).
pub fn map_chunks_on<T: Send>(
    threads: usize,
    n: usize,
    chunk: usize,
    f: impl Fn(usize, Range<usize>) -> T + Sync,
) -> Vec<T> {
    let count = n.div_ceil(chunk.max(1));
    let range = |k: usize| k * chunk..((k + 1) * chunk).min(n);
    let workers = threads.min(count);
    if workers <= 1 {
        return (0..count).map(|k| f(k, range(k))).collect();
    }
    let f = &f;
    let mut parts: Vec<(usize, T)> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..workers)
            .map(|w| {
                s.spawn(move || {
                    (w..count)
                        .step_by(workers)
                        .map(|k| (k, f(k, range(k))))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().expect("worker panicked"))
            .collect()
    });
    parts.sort_by_key(|(k, _)| *k);
    parts.into_iter().map(|(_, t)| t).collect()
}

/// Runs `f` on every item (with its index), the items split into contiguous blocks, one
/// block per worker. Each item is computed independently, so the result does not depend
/// on the thread count.
pub fn for_each_mut<T: Send>(items: &mut [T], f: impl Fn(usize, &mut T) + Sync) {
    let workers = threads().min(items.len());
    if workers <= 1 {
        items.iter_mut().enumerate().for_each(|(k, t)| f(k, t));
        return;
    }
    let block = items.len().div_ceil(workers);
    let f = &f;
    std::thread::scope(|s| {
        for (b, part) in items.chunks_mut(block).enumerate() {
            s.spawn(move || {
                for (k, t) in part.iter_mut().enumerate() {
                    f(b * block + k, t);
                }
            });
        }
    });
}
