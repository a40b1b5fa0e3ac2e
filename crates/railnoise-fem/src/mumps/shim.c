/* railnoise's C shim over MUMPS's C interface (built only with the `mumps` feature).
 *
 * The MUMPS instance structs (ZMUMPS_STRUC_C, DMUMPS_STRUC_C) change layout between
 * MUMPS versions, so they never cross into Rust: this file is compiled against the
 * headers on the machine, and Rust sees an opaque pointer plus the accessors below.
 * The shim also owns the MPI calls MUMPS needs around it (init, rank, size, broadcast).
 */
#include <limits.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <mpi.h>

#include <dmumps_c.h>
#include <zmumps_c.h>

static void rn_finalize(void) {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) {
    MPI_Finalize();
  }
}

/* MPI_Init_thread(SERIALIZED) unless MPI is initialised already (e.g. by rsmpi); a
 * finalize is registered with atexit only when this shim initialised MPI. Returns 0, or
 * -1 when MPI was finalised already, or MPI's error code. */
int rn_mpi_init(int *rank, int *size, int *thread_level) {
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized) {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (finalized) {
      return -1;
    }
    int rc = MPI_Init_thread(NULL, NULL, MPI_THREAD_SERIALIZED, thread_level);
    if (rc != MPI_SUCCESS) {
      return rc;
    }
    atexit(rn_finalize);
  } else {
    MPI_Query_thread(thread_level);
  }
  MPI_Comm_rank(MPI_COMM_WORLD, rank);
  MPI_Comm_size(MPI_COMM_WORLD, size);
  return 0;
}

/* Broadcast `count` doubles from `root` over MPI_COMM_WORLD, in chunks of < 2^31. */
int rn_mpi_bcast_f64(double *buf, int64_t count, int root) {
  while (count > 0) {
    int chunk = count > (INT_MAX / 2) ? (INT_MAX / 2) : (int)count;
    int rc = MPI_Bcast(buf, chunk, MPI_DOUBLE, root, MPI_COMM_WORLD);
    if (rc != MPI_SUCCESS) {
      return rc;
    }
    buf += chunk;
    count -= chunk;
  }
  return 0;
}

/* One set of accessors per arithmetic: P = z (complex double) or d (real double). */
#define RN_MUMPS(P, STRUC, ENTRY, SCALAR)                                                  \
  size_t rn_##P##_struct_size(void) { return sizeof(STRUC); }                              \
  void *rn_##P##_new(int sym, int world, int *infog1) {                                    \
    STRUC *id = (STRUC *)calloc(1, sizeof(STRUC));                                         \
    if (id == NULL) {                                                                      \
      *infog1 = -13;                                                                       \
      return NULL;                                                                         \
    }                                                                                      \
    id->comm_fortran = (MUMPS_INT)MPI_Comm_c2f(world ? MPI_COMM_WORLD : MPI_COMM_SELF);  \
    id->par = 1;                                                                           \
    id->sym = sym;                                                                         \
    id->job = -1;                                                                          \
    ENTRY(id);                                                                             \
    *infog1 = id->infog[0];                                                                \
    if (id->infog[0] < 0) {                                                                \
      free(id);                                                                            \
      return NULL;                                                                         \
    }                                                                                      \
    return id;                                                                             \
  }                                                                                        \
  void rn_##P##_set_icntl(void *p, int i, int v) { ((STRUC *)p)->icntl[i - 1] = v; }       \
  int rn_##P##_icntl(void *p, int i) { return ((STRUC *)p)->icntl[i - 1]; }                \
  void rn_##P##_set_structure(void *p, int n, int64_t nnz, MUMPS_INT *irn, MUMPS_INT *jcn, \
                              int distributed) {                                           \
    STRUC *id = (STRUC *)p;                                                                \
    id->n = n;                                                                             \
    if (distributed) {                                                                     \
      id->nnz_loc = nnz;                                                                   \
      id->irn_loc = irn;                                                                   \
      id->jcn_loc = jcn;                                                                   \
    } else {                                                                               \
      id->nnz = nnz;                                                                       \
      id->irn = irn;                                                                       \
      id->jcn = jcn;                                                                       \
    }                                                                                      \
  }                                                                                        \
  void rn_##P##_set_values(void *p, SCALAR *a, int distributed) {                          \
    STRUC *id = (STRUC *)p;                                                                \
    if (distributed) {                                                                     \
      id->a_loc = a;                                                                       \
    } else {                                                                               \
      id->a = a;                                                                           \
    }                                                                                      \
  }                                                                                        \
  void rn_##P##_set_rhs(void *p, SCALAR *rhs, int nrhs, int lrhs) {                        \
    STRUC *id = (STRUC *)p;                                                                \
    id->rhs = rhs;                                                                         \
    id->nrhs = nrhs;                                                                       \
    id->lrhs = lrhs;                                                                       \
  }                                                                                        \
  int rn_##P##_set_ooc_tmpdir(void *p, const char *dir) {                                  \
    STRUC *id = (STRUC *)p;                                                                \
    size_t len = strlen(dir);                                                              \
    if (len >= sizeof(id->ooc_tmpdir)) {                                                   \
      return (int)sizeof(id->ooc_tmpdir);                                                  \
    }                                                                                      \
    memcpy(id->ooc_tmpdir, dir, len + 1);                                                  \
    return 0;                                                                              \
  }                                                                                        \
  int rn_##P##_run(void *p, int job) {                                                     \
    STRUC *id = (STRUC *)p;                                                                \
    id->job = job;                                                                         \
    ENTRY(id);                                                                             \
    return id->infog[0];                                                                   \
  }                                                                                        \
  int rn_##P##_infog(void *p, int i) { return ((STRUC *)p)->infog[i - 1]; }                \
  double rn_##P##_rinfog(void *p, int i) { return (double)((STRUC *)p)->rinfog[i - 1]; }   \
  void rn_##P##_free(void *p) {                                                            \
    STRUC *id = (STRUC *)p;                                                                \
    id->job = -2;                                                                          \
    ENTRY(id);                                                                             \
    free(id);                                                                              \
  }

RN_MUMPS(z, ZMUMPS_STRUC_C, zmumps_c, ZMUMPS_COMPLEX)
RN_MUMPS(d, DMUMPS_STRUC_C, dmumps_c, DMUMPS_REAL)

/* The Rust side passes 32-bit indices and 64-bit counts: fail the build otherwise. */
_Static_assert(sizeof(MUMPS_INT) == 4, "railnoise expects MUMPS with 32-bit MUMPS_INT");
_Static_assert(sizeof(MUMPS_INT8) == 8, "railnoise expects MUMPS_INT8 of 64 bits");
_Static_assert(sizeof(ZMUMPS_COMPLEX) == 16, "ZMUMPS_COMPLEX must be two doubles");
