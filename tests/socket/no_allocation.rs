//! The socket plant allocates nothing per step: the client writes each request into one buffer
//! and reads each reply into the plant's own vectors. Counted per thread (the server, on another
//! thread, may allocate as it likes), so the other tests running beside it do not count.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::time::Duration;

use mj_ilc::plant::socket::{serve, Listener, SocketAddress, SocketPlant};
use mj_ilc::plant::{load_arm, Plant, PlantFactory, PlantOptions};

struct Counting;

thread_local! {
    // A const-initialised Cell: no lazy initialisation, no destructor, so the allocator may touch
    // it at any time.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

// SAFETY: forwards to the system allocator unchanged; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

#[test]
fn a_socket_plant_step_allocates_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let address = SocketAddress::Unix(dir.path().join("arm.sock"));
    let listener = Listener::bind(&address).unwrap();
    let arm = load_arm(None, 1e-3).unwrap();
    let server = std::thread::spawn(move || {
        let stream = listener.accept().unwrap();
        serve(stream, |_| Ok(arm.plant(PlantOptions::default())?)).unwrap();
    });
    let mut plant = SocketPlant::connect(&address, Duration::from_secs(10), 2, 1e-3).unwrap();
    let (q0, qd0) = ([-1.2, 0.4], [0.0, 0.0]);
    let (tau, d) = ([0.3, -0.2], [0.01, 0.02]);
    let mut run = |steps: usize| {
        let before = allocations();
        plant.reset(&q0, &qd0).unwrap();
        for _ in 0..steps {
            plant.step(&tau, &d).unwrap();
        }
        allocations() - before
    };
    run(10); // the buffers reach their size
    let (short, long) = (run(10), run(2000));
    assert_eq!(short, long, "allocations of 10 steps and of 2000 steps");
    drop(plant); // says bye: the server's connection ends
    server.join().unwrap();
}
