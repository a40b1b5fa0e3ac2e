//! The FFI layer over `src/mumps/shim.c`: the only `unsafe` code in the workspace.
//!
//! MUMPS's instance struct never crosses into Rust (its layout is version-specific);
//! the shim is compiled against the installed headers and Rust holds an opaque pointer.
//! Every call into MUMPS or MPI goes through [`lock`]: one MUMPS call at a time per
//! process (MPI is initialised with `MPI_THREAD_SERIALIZED`), whatever thread makes it.
#![allow(unsafe_code)]

use std::ffi::{c_int, c_void, CString};
use std::ptr::NonNull;
use std::sync::{Mutex, MutexGuard, OnceLock};

use railnoise_core::c64;

use crate::sparse::Scalar;

extern "C" {
    fn rn_mpi_init(rank: *mut c_int, size: *mut c_int, thread_level: *mut c_int) -> c_int;
    fn rn_mpi_bcast_f64(buf: *mut f64, count: i64, root: c_int) -> c_int;
}

/// The shim's accessors for one arithmetic (`z`: complex double, `d`: real double).
pub struct Api {
    new: unsafe extern "C" fn(c_int, c_int, *mut c_int) -> *mut c_void,
    set_icntl: unsafe extern "C" fn(*mut c_void, c_int, c_int),
    icntl: unsafe extern "C" fn(*mut c_void, c_int) -> c_int,
    set_structure: unsafe extern "C" fn(*mut c_void, c_int, i64, *mut i32, *mut i32, c_int),
    set_values: unsafe extern "C" fn(*mut c_void, *mut c_void, c_int),
    set_rhs: unsafe extern "C" fn(*mut c_void, *mut c_void, c_int, c_int),
    set_ooc_tmpdir: unsafe extern "C" fn(*mut c_void, *const std::ffi::c_char) -> c_int,
    run: unsafe extern "C" fn(*mut c_void, c_int) -> c_int,
    infog: unsafe extern "C" fn(*mut c_void, c_int) -> c_int,
    rinfog: unsafe extern "C" fn(*mut c_void, c_int) -> f64,
    free: unsafe extern "C" fn(*mut c_void),
}

macro_rules! api {
    ($name:ident, $new:ident, $si:ident, $gi:ident, $ss:ident, $sv:ident, $sr:ident,
     $so:ident, $run:ident, $ig:ident, $rg:ident, $free:ident) => {
        extern "C" {
            fn $new(sym: c_int, world: c_int, infog1: *mut c_int) -> *mut c_void;
            fn $si(p: *mut c_void, i: c_int, v: c_int);
            fn $gi(p: *mut c_void, i: c_int) -> c_int;
            fn $ss(p: *mut c_void, n: c_int, nnz: i64, irn: *mut i32, jcn: *mut i32, d: c_int);
            fn $sv(p: *mut c_void, a: *mut c_void, d: c_int);
            fn $sr(p: *mut c_void, rhs: *mut c_void, nrhs: c_int, lrhs: c_int);
            fn $so(p: *mut c_void, dir: *const std::ffi::c_char) -> c_int;
            fn $run(p: *mut c_void, job: c_int) -> c_int;
            fn $ig(p: *mut c_void, i: c_int) -> c_int;
            fn $rg(p: *mut c_void, i: c_int) -> f64;
            fn $free(p: *mut c_void);
        }
        static $name: Api = Api {
            new: $new,
            set_icntl: $si,
            icntl: $gi,
            set_structure: $ss,
            set_values: $sv,
            set_rhs: $sr,
            set_ooc_tmpdir: $so,
            run: $run,
            infog: $ig,
            rinfog: $rg,
            free: $free,
        };
    };
}

api!(
    ZMUMPS,
    rn_z_new,
    rn_z_set_icntl,
    rn_z_icntl,
    rn_z_set_structure,
    rn_z_set_values,
    rn_z_set_rhs,
    rn_z_set_ooc_tmpdir,
    rn_z_run,
    rn_z_infog,
    rn_z_rinfog,
    rn_z_free
);
api!(
    DMUMPS,
    rn_d_new,
    rn_d_set_icntl,
    rn_d_icntl,
    rn_d_set_structure,
    rn_d_set_values,
    rn_d_set_rhs,
    rn_d_set_ooc_tmpdir,
    rn_d_run,
    rn_d_infog,
    rn_d_rinfog,
    rn_d_free
);

mod sealed {
    pub trait Sealed {}
    impl Sealed for f64 {}
    impl Sealed for super::c64 {}
}

/// A scalar MUMPS factorises: [`c64`] (zmumps) or `f64` (dmumps).
pub trait MumpsScalar: Scalar + sealed::Sealed {
    /// The shim's accessors of this arithmetic.
    #[doc(hidden)]
    fn api() -> &'static Api;
    /// f64 words per scalar (for the broadcast).
    #[doc(hidden)]
    const WORDS: usize;
}

impl MumpsScalar for c64 {
    fn api() -> &'static Api {
        &ZMUMPS
    }
    const WORDS: usize = 2;
}

impl MumpsScalar for f64 {
    fn api() -> &'static Api {
        &DMUMPS
    }
    const WORDS: usize = 1;
}

static LOCK: Mutex<()> = Mutex::new(());

/// Serialise MUMPS/MPI calls within the process (a poisoned lock is still usable: the
/// guarded data is `()`, MUMPS's own state is checked through INFOG).
pub(crate) fn lock() -> MutexGuard<'static, ()> {
    LOCK.lock().unwrap_or_else(|e| e.into_inner())
}

/// MPI_COMM_WORLD's rank and size once MPI is initialised.
#[derive(Debug, Clone, Copy)]
pub(crate) struct World {
    pub rank: usize,
    pub size: usize,
}

static WORLD: OnceLock<Result<World, i32>> = OnceLock::new();

/// Initialise MPI (once per process) unless the application did; returns the world.
pub(crate) fn mpi_world() -> Result<World, i32> {
    *WORLD.get_or_init(|| {
        let _g = lock();
        let (mut rank, mut size, mut level) = (0, 0, 0);
        // SAFETY: the out-pointers point to live locals; the shim only calls MPI's
        // init/query functions, serialised by the lock.
        let rc = unsafe { rn_mpi_init(&mut rank, &mut size, &mut level) };
        if rc != 0 {
            return Err(rc);
        }
        // `level` < MPI_THREAD_SERIALIZED only when the application initialised MPI
        // itself with a lower level; the lock still serialises our calls (see the manual).
        let _ = level;
        Ok(World {
            rank: rank.max(0) as usize,
            size: size.max(1) as usize,
        })
    })
}

/// Broadcast `buf` from rank 0 of MPI_COMM_WORLD (collective: every rank calls it).
pub(crate) fn bcast<T: MumpsScalar>(buf: &mut [T]) -> Result<(), i32> {
    let _g = lock();
    let count = (buf.len() * T::WORDS) as i64;
    // SAFETY: T is f64 or c64 (= two f64, #[repr(C)]), so the slice is `count` valid,
    // initialised, exclusively borrowed f64 words.
    let rc = unsafe { rn_mpi_bcast_f64(buf.as_mut_ptr().cast::<f64>(), count, 0) };
    if rc == 0 {
        Ok(())
    } else {
        Err(rc)
    }
}

/// One MUMPS instance (JOB = −1 done) that owns the index and value arrays MUMPS
/// points into, so they live and stay in place as long as the instance.
pub(crate) struct Instance<T: MumpsScalar> {
    ptr: NonNull<c_void>,
    irn: Vec<i32>,
    jcn: Vec<i32>,
    values: Vec<T>,
    distributed: bool,
}

// SAFETY: the instance is owned by one `Instance` value (no aliasing pointer escapes),
// and every call into it goes through the process-wide lock, so moving it to another
// thread cannot race. MUMPS keeps no thread-local state between calls.
unsafe impl<T: MumpsScalar> Send for Instance<T> {}

impl<T: MumpsScalar> Instance<T> {
    /// JOB = −1 with SYM = `sym`, PAR = 1, on MPI_COMM_WORLD (`world`) or MPI_COMM_SELF.
    /// Error: INFOG(1).
    pub fn new(sym: i32, world: bool) -> Result<Instance<T>, i32> {
        let _g = lock();
        let mut infog1 = 0;
        // SAFETY: the shim allocates and initialises the struct; `infog1` is a live local.
        let p = unsafe { (T::api().new)(sym, i32::from(world), &mut infog1) };
        match NonNull::new(p) {
            Some(ptr) => Ok(Instance {
                ptr,
                irn: Vec::new(),
                jcn: Vec::new(),
                values: Vec::new(),
                distributed: false,
            }),
            None => Err(if infog1 < 0 { infog1 } else { -13 }),
        }
    }

    /// ICNTL(i) = v (1-based, as in MUMPS's manual; i in 1..=60).
    pub fn set_icntl(&mut self, i: i32, v: i32) {
        if (1..=60).contains(&i) {
            let _g = lock();
            // SAFETY: live instance, index checked against icntl[60].
            unsafe { (T::api().set_icntl)(self.ptr.as_ptr(), i, v) }
        }
    }

    /// ICNTL(i) (0 outside 1..=60).
    pub fn icntl(&self, i: i32) -> i32 {
        if !(1..=60).contains(&i) {
            return 0;
        }
        let _g = lock();
        // SAFETY: live instance, index checked.
        unsafe { (T::api().icntl)(self.ptr.as_ptr(), i) }
    }

    /// INFOG(i) (0 outside 1..=80).
    pub fn infog(&self, i: i32) -> i32 {
        if !(1..=80).contains(&i) {
            return 0;
        }
        let _g = lock();
        // SAFETY: live instance, index checked against infog[80].
        unsafe { (T::api().infog)(self.ptr.as_ptr(), i) }
    }

    /// RINFOG(i) (0 outside 1..=40).
    pub fn rinfog(&self, i: i32) -> f64 {
        if !(1..=40).contains(&i) {
            return 0.0;
        }
        let _g = lock();
        // SAFETY: live instance, index checked against rinfog[40].
        unsafe { (T::api().rinfog)(self.ptr.as_ptr(), i) }
    }

    /// The (1-based) coordinates of this process's entries; the values array gets the
    /// same length (zeros until [`Instance::set_values`]).
    pub fn set_structure(&mut self, n: i32, irn: Vec<i32>, jcn: Vec<i32>, distributed: bool) {
        let len = irn.len().min(jcn.len());
        self.irn = irn;
        self.jcn = jcn;
        self.irn.truncate(len);
        self.jcn.truncate(len);
        self.values = vec![T::zero(); len];
        self.distributed = distributed;
        let d = i32::from(distributed);
        let _g = lock();
        // SAFETY: the arrays are owned by `self` and not resized until the next
        // `set_structure`, which re-points MUMPS at the new ones; `len` entries each.
        unsafe {
            (T::api().set_structure)(
                self.ptr.as_ptr(),
                n,
                len as i64,
                self.irn.as_mut_ptr(),
                self.jcn.as_mut_ptr(),
                d,
            );
            (T::api().set_values)(
                self.ptr.as_ptr(),
                self.values.as_mut_ptr().cast::<c_void>(),
                d,
            );
        }
    }

    /// Copy this process's values (same length as the structure; a shorter or longer
    /// slice is copied up to the common length — the caller checks the pattern).
    pub fn set_values(&mut self, values: &[T]) {
        let len = self.values.len().min(values.len());
        self.values[..len].copy_from_slice(&values[..len]);
    }

    /// OOC_TMPDIR; error: the maximal length in bytes (or 0 for an interior NUL).
    pub fn set_ooc_tmpdir(&mut self, dir: &str) -> Result<(), usize> {
        let c = CString::new(dir).map_err(|_| 0usize)?;
        let _g = lock();
        // SAFETY: `c` is a NUL-terminated string alive for the call; the shim copies it
        // into the struct after checking its length.
        let rc = unsafe { (T::api().set_ooc_tmpdir)(self.ptr.as_ptr(), c.as_ptr()) };
        if rc == 0 {
            Ok(())
        } else {
            Err(rc.max(0) as usize)
        }
    }

    /// JOB = `job` (1 analysis, 2 factorisation); returns INFOG(1).
    pub fn run(&mut self, job: i32) -> i32 {
        let _g = lock();
        // SAFETY: live instance whose structure/value pointers point into `self`'s
        // arrays (set by `set_structure`).
        unsafe { (T::api().run)(self.ptr.as_ptr(), job) }
    }

    /// JOB = 3 on `rhs` (n × nrhs, column-major, leading dimension n): the solution
    /// replaces it on the host. Returns INFOG(1).
    pub fn solve(&mut self, rhs: &mut [T], n: i32, nrhs: i32) -> i32 {
        if (n as i64) * (nrhs as i64) != rhs.len() as i64 || n < 1 || nrhs < 1 {
            return -22;
        }
        let _g = lock();
        // SAFETY: `rhs` holds exactly n × nrhs initialised scalars, exclusively borrowed
        // for the call; the pointer is cleared again before the lock is released.
        unsafe {
            let p = self.ptr.as_ptr();
            (T::api().set_rhs)(p, rhs.as_mut_ptr().cast::<c_void>(), nrhs, n);
            let info = (T::api().run)(p, 3);
            (T::api().set_rhs)(p, std::ptr::null_mut(), 0, 0);
            info
        }
    }
}

impl<T: MumpsScalar> Drop for Instance<T> {
    fn drop(&mut self) {
        let _g = lock();
        // SAFETY: JOB = −2 frees MUMPS's internal data; the shim then frees the struct.
        // The pointer is not used afterwards.
        unsafe { (T::api().free)(self.ptr.as_ptr()) }
    }
}
