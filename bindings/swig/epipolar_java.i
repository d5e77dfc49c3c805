/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * epipolar_java.i - the Java part of the SWIG interface (included by
 * epipolar.i under SWIGJAVA). Package org.epipolar (swig -package).
 *
 * Generated classes: Epipolar (the C free functions, static), FmatHandle
 * and ReconHandle (the opaque handles, AutoCloseable), one Java enum per C
 * enum (FmatMethod, FmatParam, StatusCode, ...), EpipolarConstants, and the
 * package-private EpipolarJNI. The hand-written classes of
 * bindings/java/src (FundamentalEstimator, Reconstruction, ...) build on them.
 *
 * Arrays. Every C array is a Java array; a null Java array is passed as
 * NULL and the library judges it (it validates every pointer; some outputs
 * are optional). Counts never reach Java: each (pointer, size_t n) pair is
 * one array whose n comes from its length, and the other arrays of the call
 * must match that n:
 *   (const double *x2, size_t n), (double *x2_out, size_t n)   n = length / 2
 *   (double *X_out, size_t n)                                  n = length / 3
 *   (double *err_out, size_t n), (unsigned char *in_front_out, size_t n),
 *   (unsigned char *mask_out, size_t n)                        n = length (boolean[] for bytes)
 *   tied to that n: const double *x1, const double *x2 (when not followed by n),
 *                   double *x1_out, double *x2_out (2n),
 *                   double *err_out (n), double *X_out (3n), unsigned char *in_front_out (n)
 *   fixed: const double F[9], double F_out[9], cov_out[81], ... (the C size)
 *   single outputs: double *value_out, *lo_out, *hi_out, *default_out, *f_out, *sd_out, *E_out (double[],
 *                   length >= 1), int *count_out, *key_out, *kind_out, *model_out (int[], length >= 1),
 *                   const char **name_out, **doc_out (String[], length >= 1)
 *   const double *cov_F: 81 doubles or null.
 * The header names its parameters by these rules; a pointer no rule covers
 * would become a SWIGTYPE_p_ class, which the build rejects.
 *
 * JNI discipline (so that no path leaks or touches a Java array wrongly):
 *   "in"      looks at lengths only and may throw and return: nothing is held yet;
 *   "check"   checks lengths against n and takes the array elements; it never returns:
 *             on a problem it throws (the exception stays pending) and leaves NULL,
 *             and takes nothing more once an exception is pending;
 *   the C function runs (NULL where nothing was taken: it fails cleanly);
 *   "out"     throws for a failure status unless an exception is already pending;
 *   "argout"  copies outputs back only when no exception is pending (the library
 *             leaves outputs untouched on failure, and so does Java);
 *   "freearg" releases inputs without copying them back (JNI_ABORT).
 */

/* ---------------------------------------------------------------- runtime */
%{
#include <stdio.h>

#define EPI_SWIG_PENDING ((*jenv)->ExceptionCheck(jenv))
#define EPI_SWIG_GET(K, a) ((*jenv)->Get##K##ArrayElements(jenv, (a), NULL))
#define EPI_SWIG_RELEASE(K, a, p, mode) ((*jenv)->Release##K##ArrayElements(jenv, (a), (p), (mode)))

/* Throw org.epipolar.EpipolarException(status, message). Non-ASCII bytes
 * are replaced: NewStringUTF wants modified UTF-8. */
static void epi_swig_java_throw(JNIEnv *jenv, int status, const char *msg)
{
    char text[512];
    size_t i;
    jclass cls;
    jmethodID ctor;
    jstring jmsg;
    jobject ex;
    if (msg == NULL || msg[0] == '\0')
        msg = epi_status_message(status);
    for (i = 0; msg[i] != '\0' && i + 1 < sizeof text; i++)
        text[i] = (msg[i] > 0 && msg[i] < 127) ? msg[i] : '?';
    text[i] = '\0';
    cls = (*jenv)->FindClass(jenv, "org/epipolar/EpipolarException");
    if (cls == NULL)
        return; /* NoClassDefFoundError is pending */
    ctor = (*jenv)->GetMethodID(jenv, cls, "<init>", "(ILjava/lang/String;)V");
    jmsg = ctor ? (*jenv)->NewStringUTF(jenv, text) : NULL;
    ex = jmsg ? (*jenv)->NewObject(jenv, cls, ctor, (jint)status, jmsg) : NULL;
    if (ex != NULL) {
        (*jenv)->Throw(jenv, (jthrowable)ex);
        (*jenv)->DeleteLocalRef(jenv, ex);
    }
    if (jmsg != NULL)
        (*jenv)->DeleteLocalRef(jenv, jmsg);
    (*jenv)->DeleteLocalRef(jenv, cls);
}

/* The count of the call's points for the "tied" arrays below: a function with
 * a counted array declares its own epi_swig_n (in the "in" typemap), which
 * hides this one. A function whose x1 (say) has no count in the header
 * sees this sentinel, and the binding refuses any array for it rather than
 * let C read past its end: declare such a fixed size as an array in
 * epipolar.h (const double x1[14]) and the fixed-size typemap applies. */
static const size_t epi_swig_n = (size_t)-1;

static void epi_swig_java_badlen(JNIEnv *jenv, const char *name, jsize got, const char *want, long long n)
{
    char text[200];
    snprintf(text, sizeof text, "%s has length %d, must be %s%lld", name, (int)got, want, n);
    SWIG_JavaThrowException(jenv, SWIG_JavaIllegalArgumentException, text);
}
%}

%define %epi_raise(STATUS, MESSAGE)
epi_swig_java_throw(jenv, (int)(STATUS), (MESSAGE))
%enddef

/* ---------------------------------------------------------------- names */
/* Enums: the Java enums (FmatMethod.LS, FmatInit.LS, ...) are written by
 * gen_swig.py, because SWIG keeps C scoping for C enum items even after a
 * %rename and would drop the second LS (swig/swig#2971). SWIG passes the
 * value as an int and the typemaps convert. */
%include "enumtypeunsafe.swg"
%rename("$ignore", %$isenum) "";
%rename("$ignore", %$isenumitem) "";
%define %epi_enum(C, CAMEL)
%typemap(jstype) C, enum C "CAMEL"
%typemap(javain) C, enum C "$javainput.value()"
%typemap(javaout) C, enum C {
    return CAMEL.of($jnicall);
  }
%enddef
%define %epi_enum_item(C, SHORT) %enddef
%define %epi_constant(C, SHORT) %rename(SHORT) C; %enddef
%define %epi_function(C, CAMEL, SNAKE) %rename(CAMEL) C; %enddef
%define %epi_method(H, VERB, CAMEL, C)
%ignore C;
%rename(CAMEL) H::VERB;
%enddef

%javaconst(1); /* #define constants keep the values written in the header */

%pragma(java) jniclassclassmodifiers="final class"
%pragma(java) jniclasscode=%{
  static {
    NativeLibrary.load();
  }

  private EpipolarJNI() {}
%}
%pragma(java) moduleclassmodifiers="/**
 * The C API of libepipolar, one static method per free function of epipolar.h
 * (generated by SWIG). Failure statuses throw {@link EpipolarException}; a
 * method returns the status (0, or a warning &gt; 0) otherwise.
 */
public final class"
%pragma(java) modulecode=%{
  private Epipolar() {}
%}

/* ---------------------------------------------------------------- handles
 * A handle class owns its C handle: close() (AutoCloseable, try-with-
 * resources) frees it at once, a second close() does nothing, and a
 * java.lang.ref.Cleaner frees a handle that was never closed once the object
 * is unreachable (no finalize). A closed handle passes NULL to C, which
 * fails cleanly with EPI_E_INVALID_ARG. The JNI method receives the Java
 * object as well as the pointer, so the object stays reachable (and the
 * Cleaner idle) while C runs. One handle per thread, as in C. */
%define %epi_handle_lang(H, CAMEL)
%rename(CAMEL##Handle) H;
%epi_java_handle(H, delete_##CAMEL##Handle)
%enddef
%define %epi_java_handle(H, DELETE)
%typemap(javaclassmodifiers) struct H "/** The raw C handle " #H " (generated by SWIG). */\npublic final class"
%typemap(javainterfaces) struct H "AutoCloseable"
%typemap(javafinalize) struct H ""
%typemap(javabody) struct H %{
  private transient long swigCPtr;
  private final java.lang.ref.Cleaner.Cleanable swigCleanable;

  private static final class Free implements Runnable {
    private final long ptr;

    Free(long ptr) {
      this.ptr = ptr;
    }

    @Override
    public void run() {
      $imclassname.DELETE(ptr);
    }
  }

  $javaclassname(long cPtr, boolean cMemoryOwn) {
    swigCPtr = cPtr;
    swigCleanable = (cMemoryOwn && cPtr != 0) ? NativeLibrary.CLEANER.register(this, new Free(cPtr)) : null;
  }

  static long getCPtr($javaclassname obj) {
    return (obj == null) ? 0 : obj.swigCPtr;
  }

  /** @return true once {@link #close()} has run. */
  public synchronized boolean isClosed() {
    return swigCPtr == 0;
  }
%}
%typemap(javadestruct, methodname="close", methodmodifiers="/** Free the C handle now; later calls do nothing. */\n  @Override\n  public synchronized") struct H {
    swigCPtr = 0;
    if (swigCleanable != null) {
      swigCleanable.clean(); // runs Free at most once
    }
  }
%enddef

/* ---------------------------------------------------------------- arrays */
%define %epi_java_types(PARAMS, JNI, JARR)
%typemap(jni) PARAMS #JNI
%typemap(jtype) PARAMS #JARR
%typemap(jstype) PARAMS #JARR
%typemap(javain) PARAMS "$javainput"
%enddef

/* (T *NAME, size_t n): the array gives n = length / PER. */
%define %epi_counted(T, NAME, PER, K, JNI, JARR, OUTPUT)
%epi_java_types((T *NAME, size_t n), JNI, JARR)
%typemap(in) (T *NAME, size_t n) %{
  size_t epi_swig_n = 0;
  if ($input) {
    jsize epi_len = (*jenv)->GetArrayLength(jenv, $input);
    if (epi_len % PER != 0) {
      epi_swig_java_badlen(jenv, "$1_name", epi_len, "a multiple of ", PER);
      return $null;
    }
    epi_swig_n = (size_t)(epi_len / PER);
  }
  $1 = NULL;
  $2 = epi_swig_n;
%}
%typemap(check) (T *NAME, size_t n) %{
  if ($input && !EPI_SWIG_PENDING)
    $1 = ($1_ltype)EPI_SWIG_GET(K, $input);
%}
#if OUTPUT
%typemap(argout) (T *NAME, size_t n) %{
  if ($1) {
    EPI_SWIG_RELEASE(K, $input, $1, EPI_SWIG_PENDING ? JNI_ABORT : 0);
    $1 = NULL;
  }
%}
#else
%typemap(freearg) (T *NAME, size_t n) %{
  if ($1)
    EPI_SWIG_RELEASE(K, $input, ($1_ltype)$1, JNI_ABORT);
%}
#endif
%enddef

/* T *NAME tied to the n of the call's counted array: length PER * n. */
%define %epi_tied(T, NAME, PER, K, JNI, JARR, OUTPUT)
%epi_java_types(T *NAME, JNI, JARR)
%typemap(in) T *NAME %{
  $1 = NULL;
%}
%typemap(check) T *NAME %{
  if ($input && !EPI_SWIG_PENDING) {
    jsize epi_len = (*jenv)->GetArrayLength(jenv, $input);
    if (epi_swig_n == (size_t)-1)
      SWIG_JavaThrowException(jenv, SWIG_JavaIllegalArgumentException,
                              "the array argument $1_name has no size in the header, so Java cannot pass it safely");
    else if ((size_t)epi_len != (size_t)PER * epi_swig_n)
      epi_swig_java_badlen(jenv, "$1_name", epi_len, "", (long long)(PER * epi_swig_n));
    else
      $1 = ($1_ltype)EPI_SWIG_GET(K, $input);
  }
%}
#if OUTPUT
%typemap(argout) T *NAME %{
  if ($1) {
    EPI_SWIG_RELEASE(K, $input, $1, EPI_SWIG_PENDING ? JNI_ABORT : 0);
    $1 = NULL;
  }
%}
#else
%typemap(freearg) T *NAME %{
  if ($1)
    EPI_SWIG_RELEASE(K, $input, ($1_ltype)$1, JNI_ABORT);
%}
#endif
%enddef

%epi_counted(const double, x2, 2, Double, jdoubleArray, double[], 0)
%epi_counted(double, x2_out, 2, Double, jdoubleArray, double[], 1)
%epi_counted(double, X_out, 3, Double, jdoubleArray, double[], 1)
%epi_counted(double, err_out, 1, Double, jdoubleArray, double[], 1)
%epi_counted(unsigned char, in_front_out, 1, Boolean, jbooleanArray, boolean[], 1)
%epi_counted(unsigned char, mask_out, 1, Boolean, jbooleanArray, boolean[], 1)
%epi_tied(const double, x1, 2, Double, jdoubleArray, double[], 0)
%epi_tied(const double, x2, 2, Double, jdoubleArray, double[], 0) /* x2 without its n */
%epi_tied(double, x1_out, 2, Double, jdoubleArray, double[], 1)
%epi_tied(double, x2_out, 2, Double, jdoubleArray, double[], 1)
%epi_tied(double, err_out, 1, Double, jdoubleArray, double[], 1)
%epi_tied(double, X_out, 3, Double, jdoubleArray, double[], 1)
%epi_tied(unsigned char, in_front_out, 1, Boolean, jbooleanArray, boolean[], 1)

/* Fixed sizes: copied through a local array (no JNI resource is held), in
 * from Java for inputs and for outputs too (an output the library leaves
 * unwritten keeps its Java value), back to Java for outputs on success. */
%define %epi_fixed(PARAMS, SIZE, ATLEAST, OUTPUT)
%epi_java_types(PARAMS, jdoubleArray, double[])
%typemap(in) PARAMS (double temp[SIZE]) %{
  $1 = NULL;
  if ($input) {
    jsize epi_len = (*jenv)->GetArrayLength(jenv, $input);
    if (ATLEAST ? epi_len < SIZE : epi_len != SIZE) {
      epi_swig_java_badlen(jenv, "$1_name", epi_len, ATLEAST ? "at least " : "", SIZE);
      return $null;
    }
    (*jenv)->GetDoubleArrayRegion(jenv, $input, 0, SIZE, (jdouble *)temp);
    $1 = temp;
  }
%}
#if OUTPUT
%typemap(argout) PARAMS %{
  if ($1 && !EPI_SWIG_PENDING)
    (*jenv)->SetDoubleArrayRegion(jenv, $input, 0, SIZE, (const jdouble *)$1);
%}
#endif
%enddef

%epi_fixed(const double [ANY], $1_dim0, 0, 0)
%epi_fixed(double [ANY], $1_dim0, 0, 1)
%epi_fixed(const double *cov_F, 81, 0, 0)
%epi_fixed(double *value_out, 1, 1, 1)
%epi_fixed(double *lo_out, 1, 1, 1)
%epi_fixed(double *hi_out, 1, 1, 1)
%epi_fixed(double *f_out, 1, 1, 1)
%epi_fixed(double *sd_out, 1, 1, 1)
%epi_fixed(double *E_out, 1, 1, 1)

/* A single int output (int *count_out): int[] of length >= 1. */
%define %epi_int_out(PARAM)
%epi_java_types(PARAM, jintArray, int[])
%typemap(in) PARAM (int temp) %{
  $1 = NULL;
  if ($input) {
    jint epi_j = 0;
    if ((*jenv)->GetArrayLength(jenv, $input) < 1) {
      epi_swig_java_badlen(jenv, "$1_name", (*jenv)->GetArrayLength(jenv, $input), "at least ", 1);
      return $null;
    }
    (*jenv)->GetIntArrayRegion(jenv, $input, 0, 1, &epi_j);
    temp = (int)epi_j;
    $1 = &temp;
  }
%}
%typemap(argout) PARAM %{
  if ($1 && !EPI_SWIG_PENDING) {
    jint epi_j = (jint)*$1;
    (*jenv)->SetIntArrayRegion(jenv, $input, 0, 1, &epi_j);
  }
%}
%enddef
%epi_int_out(int *count_out)
%epi_int_out(int *kind_out)
%epi_int_out(int *key_out)
%epi_int_out(int *model_out)
%epi_fixed(double *default_out, 1, 1, 1)

/* A static string output (const char **name_out): String[] of length >= 1. */
%define %epi_string_out(PARAM)
%typemap(jni) PARAM "jobjectArray"
%typemap(jtype) PARAM "String[]"
%typemap(jstype) PARAM "String[]"
%typemap(javain) PARAM "$javainput"
%typemap(in) PARAM (const char *temp = NULL) %{
  $1 = NULL;
  if ($input) {
    if ((*jenv)->GetArrayLength(jenv, $input) < 1) {
      epi_swig_java_badlen(jenv, "$1_name", (*jenv)->GetArrayLength(jenv, $input), "at least ", 1);
      return $null;
    }
    $1 = ($1_ltype)&temp;
  }
%}
%typemap(argout) PARAM %{
  if ($1 && temp$argnum && !EPI_SWIG_PENDING) {
    jstring epi_s = (*jenv)->NewStringUTF(jenv, temp$argnum);
    if (epi_s) {
      (*jenv)->SetObjectArrayElement(jenv, $input, 0, epi_s);
      (*jenv)->DeleteLocalRef(jenv, epi_s);
    }
  }
%}
%enddef
%epi_string_out(const char **name_out)
%epi_string_out(const char **doc_out)
