//! Where the row functions put their values ([`Slot`]): an `f32` already there, or room not
//! yet written, so that one loop serves a point's scratch values and a grid's fresh planes,
//! which are then written once, with no pass of zeros before the values.

use std::mem::MaybeUninit;

/// Where a row function puts a value: an `f32` already there (a point's, a scratch row's) or
/// the room of a grid row not yet written (`grid::UnfilledRow`). The same loops serve both.
pub(crate) trait Slot: Sized {
    /// Puts `v` here.
    fn put(&mut self, v: f32);

    /// `row`, every slot of which has been put, as the values put.
    ///
    /// # Safety
    /// Every slot of `row` must have been [`Slot::put`].
    unsafe fn written(row: &mut [Self]) -> &mut [f32];
}

impl Slot for f32 {
    #[inline(always)]
    fn put(&mut self, v: f32) {
        *self = v;
    }

    #[inline(always)]
    unsafe fn written(row: &mut [Self]) -> &mut [f32] {
        row
    }
}

impl Slot for MaybeUninit<f32> {
    #[inline(always)]
    fn put(&mut self, v: f32) {
        self.write(v);
    }

    #[inline(always)]
    unsafe fn written(row: &mut [Self]) -> &mut [f32] {
        // SAFETY: every value was put (the caller's); `MaybeUninit<f32>` has `f32`'s layout.
        unsafe { std::slice::from_raw_parts_mut(row.as_mut_ptr().cast::<f32>(), row.len()) }
    }
}

/// `row` with `value` put in every slot.
#[inline(always)]
pub(crate) fn filled<S: Slot>(row: &mut [S], value: f32) -> &mut [f32] {
    for s in row.iter_mut() {
        s.put(value);
    }
    // SAFETY: every slot was just put.
    unsafe { S::written(row) }
}
