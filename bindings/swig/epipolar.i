/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * epipolar.i - the SWIG interface of libepipolar, shared by every language.
 *
 * The layer is thin on purpose (STYLE.md section 11): SWIG reads
 * include/epipolar.h itself (its "#if defined(SWIG)" branch makes EPI_API
 * empty), so a new C function, enum or constant reaches every language with
 * no hand-written glue. What cannot be said once for all languages lives in
 * one file per language (epipolar_java.i, ...), which defines:
 *
 *   %epi_raise(status, message)  raise the language's exception for a failure status
 *   EPI_SWIG_PENDING             (C expression) true when an exception is already raised
 *   %epi_handle_lang(h, Camel)   the class of an opaque handle
 *   %epi_enum / %epi_enum_item / %epi_constant / %epi_function / %epi_method
 *                                the names, as listed by the generated epipolar_gen.i
 *                                (for Java the generator also writes the Java enums)
 *   the array typemaps: (pointer, count) pairs arrive as one array whose count
 *                                comes from its length; a raw count never reaches the language.
 *
 * epipolar_gen.i is generated from the header by gen_swig.py (build
 * directory): the name lists, and one %extend block per handle whose methods
 * are declared WITHOUT bodies, so SWIG binds method <verb> of struct epi_<h>
 * to our own function epi_<h>_<verb>(self, ...). No C shim exists.
 */

#if defined(SWIGJAVA)
%module(jniclassname="EpipolarJNI") Epipolar
#else
%module epipolar_swig
#endif

%{
#include "epipolar.h"
%}

%include "exception.i" /* SWIG_exception, for a handle that cannot be allocated */

/* ---------------------------------------------------------------- statuses
 * One typemap for every status: < 0 raises the language's exception with the
 * library's message, >= 0 (success, or a warning whose outputs are written)
 * is returned as an integer. Functions without a handle can only give the
 * generic sentence of epi_status_message; handle methods return a typedef of
 * epi_status (epi_swig_<h>_status) whose typemap reads the handle's own,
 * specific message. The typemap never returns early, so that the language's
 * cleanup of the arguments (the "argout" and "freearg" typemaps) always runs. */
%define %epi_status_typemap(TYPE, MESSAGE)
%typemap(out) TYPE %{
  if ($1 < 0 && !(EPI_SWIG_PENDING)) {
    %epi_raise($1, MESSAGE);
  }
  $typemap(out, int)
%}
%enddef

/* ---------------------------------------------------------------- handles
 * SWIG sees an empty struct for each opaque handle (C code never sees it);
 * the constructor and destructor are our create/free pair. create returns
 * NULL only when out of memory. */
%define %epi_handle(H, CAMEL, CREATE, FREE, LASTMSG, STATUS)
%{
typedef epi_status STATUS;
%}
typedef epi_status STATUS;
%epi_status_typemap(STATUS, LASTMSG(arg1))
%epi_handle_lang(H, CAMEL)
%ignore CREATE;
%ignore FREE;
struct H {};
%exception H::H {
  $action
  if (!result) {
    SWIG_exception(SWIG_MemoryError, "out of memory: cannot create an " #H " handle");
  }
}
%extend H {
  H() { return CREATE(); }
  ~H() { FREE($self); }
}
%enddef

/* ---------------------------------------------------------------- languages */
#if defined(SWIGJAVA)
%include "epipolar_java.i"
#else
#  error "epipolar.i: no per-language file for this SWIG language yet (see docs/java.md, 'Other languages')"
#endif

%epi_status_typemap(epi_status, epi_status_message($1))

/* caller-supplied allocators take C function pointers: C callers only
 * (a binding's memory is its runtime's; docs/embedded.md) */
%ignore epi_fmat_create_with_allocator;
%ignore epi_recon_create_with_allocator;
%ignore epi_emat_create_with_allocator;
%ignore epi_hmat_create_with_allocator;
/* The batch entry point takes flat arrays with offsets and per-pair
 * outputs that no typemap covers; Java callers verify many pairs with one
 * handle per thread (docs/scale.md). */
%ignore epi_fmat_estimate_batch;
%ignore epi_fmat::estimate_batch(const double *, const double *, const size_t *, size_t, int, double *, epi_status *,
                                 unsigned char *, double *);

%include "epipolar_gen.i"
%include "epipolar.h"
