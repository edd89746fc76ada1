//! `probe_unwind(depth)` panics `depth` frames down, with a guard on every
//! frame, and catches the panic at the top, silently (a panic hook that
//! prints nothing, as in the FMU's library). Returns the number of guards
//! dropped during the unwinding (= `depth` when unwinding works), -1 when
//! the panic was not caught.

use std::cell::Cell;
use std::ffi::c_int;
use std::panic::{catch_unwind, AssertUnwindSafe};

struct Guard<'a>(&'a Cell<c_int>);

impl Drop for Guard<'_> {
    fn drop(&mut self) {
        self.0.set(self.0.get() + 1);
    }
}

#[inline(never)]
fn descend(depth: c_int, dropped: &Cell<c_int>) -> c_int {
    let _guard = Guard(dropped);
    if depth <= 1 {
        panic!("probe panic at the bottom");
    }
    descend(std::hint::black_box(depth - 1), dropped) + 1
}

#[no_mangle]
pub extern "C" fn probe_unwind(depth: c_int) -> c_int {
    std::panic::set_hook(Box::new(|_| {}));
    let dropped = Cell::new(0);
    let caught = catch_unwind(AssertUnwindSafe(|| descend(depth, &dropped)));
    let _ = std::panic::take_hook();
    match caught {
        Err(payload) if payload.downcast_ref::<&str>() == Some(&"probe panic at the bottom") => {
            dropped.get()
        }
        _ => -1,
    }
}
