//! Runs the warp's distance kernels with the widest vector instructions the CPU has.
//!
//! The crate is built for the x86-64 baseline (two doubles or four singles per SSE2 register),
//! so that one binary runs everywhere. The kernels of `shape.rs`, `assignment.rs` and
//! `bound.rs` are plain loops over chunks of [`LANES`] doubles (or 16 singles in `bound.rs`),
//! which the compiler vectorises for whatever instruction set the code is compiled for.
//! [`widest_method!`] compiles a kernel a second time for AVX-512 (eight doubles or 16 singles
//! per register) and picks that copy at run time where the CPU supports it.
//!
//! Both copies compute the same values bit for bit: the kernels only add, subtract, multiply,
//! take square roots and minima, each correctly rounded whatever the vector width, and every
//! sum is taken in the same order in both (no fused multiply-add is enabled). A database is
//! therefore the same on every machine.

/// The chunk width the kernels are written in: one AVX-512 register of doubles.
pub(super) const LANES: usize = 8;

/// True when this CPU runs the AVX-512 copies (checked once, then cached by the standard
/// library).
#[inline]
pub(super) fn has_avx512() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx512f")
            && std::arch::is_x86_feature_detected!("avx512dq")
            && std::arch::is_x86_feature_detected!("avx512vl")
    }
    #[cfg(not(target_arch = "x86_64"))]
    false
}

/// Defines a method that runs the `#[inline(always)]` method `$kernel` of `$owner` with the
/// same arguments, compiled for AVX-512 where [`has_avx512`] says the CPU has it and for the
/// baseline elsewhere.
macro_rules! widest_method {
    (
        $(#[$attr:meta])*
        $vis:vis fn $name:ident(&mut $owner:ty $(, $arg:ident: $ty:ty)* $(,)?) -> $ret:ty
            => $kernel:ident
    ) => {
        $(#[$attr])*
        $vis fn $name(&mut self $(, $arg: $ty)*) -> $ret {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx512f,avx512dq,avx512vl,avx2,avx")]
                fn wide(this: &mut $owner $(, $arg: $ty)*) -> $ret {
                    this.$kernel($($arg),*)
                }
                if $crate::warp::simd::has_avx512() {
                    // SAFETY: the CPU supports every feature `wide` is compiled for.
                    return unsafe { wide(self $(, $arg)*) };
                }
            }
            self.$kernel($($arg),*)
        }
    };
}
pub(super) use widest_method;
