# SPDX-License-Identifier: BSD-3-Clause
# Generate the repeated part of the SWIG interface from include/epipolar.h,
# so that a new C function, enum or constant reaches every SWIG language
# without hand-written glue (STYLE.md section 11).
#
#   cmake -DHEADER=include/epipolar.h -DOUTPUT=epipolar_gen.i
#         [-DJAVA_DIR=<dir> -DJAVA_PACKAGE=org.epipolar] [-DCLEAN_DIR=<dir>] -P gen_swig.cmake
#
# JAVA_DIR: also write one Java enum per C enum there (SWIG cannot: see
# below), items without the prefix common to their enum, the header's
# comments as javadoc. CLEAN_DIR: delete the *.java files SWIG wrote there
# last time, so that no class of an older interface survives.
#
# The .i output is a list of macro calls; each language's .i file defines
# what they mean (Java: camelCase names; a language with flat namespaces
# would keep the prefixed enum names and use snake_case):
#
#   %epi_enum(c_name, CamelName)               an enum type (epi_fmat_method -> FmatMethod)
#   %epi_enum_item(C_NAME, SHORT)              an enum item without the prefix common to its enum
#   %epi_constant(C_NAME, SHORT)               an integer #define EPI_X
#   %epi_function(c_name, camelName, snake)    a free function epi_x (snake = name without epi_)
#   %epi_handle(h, Camel, h_create, h_free, h_last_message, epi_swig_<h>_status)
#                                              an opaque handle "typedef struct h h" (names spelled
#                                              out: SWIG does not paste tokens inside typemap code)
#   %epi_method(h, verb, camelVerb, c_name)    epi_<h>_<verb>(h *self, ...) becomes a method
#
# followed by one %extend block per handle that declares each method WITHOUT
# a body: in C, SWIG binds method <verb> of struct epi_<h> to our own
# function epi_<h>_<verb>(self, ...), so the naming scheme is the glue.
# Methods returning epi_status return epi_swig_<h>_status instead, a typedef
# whose typemap reads the handle's own message (epi_<h>_last_message).
#
# Conventions this relies on (all stated in the header): handles are
# "typedef struct epi_<h> epi_<h>;" with epi_<h>_create(void) and
# epi_<h>_free(epi_<h> *); a method takes the handle as its first argument.

cmake_minimum_required(VERSION 3.16)

if(NOT HEADER OR NOT OUTPUT)
  message(FATAL_ERROR "usage: cmake -DHEADER=epipolar.h -DOUTPUT=out.i "
                      "[-DJAVA_DIR=dir -DJAVA_PACKAGE=pkg] [-DCLEAN_DIR=dir] -P gen_swig.cmake")
endif()
if(CLEAN_DIR) # SWIG's Java output of the previous run
  file(GLOB _old "${CLEAN_DIR}/*.java")
  if(_old)
    file(REMOVE ${_old})
  endif()
endif()
file(READ "${HEADER}" src)

# ---- strip comments (block comments by scanning; CMake regex is greedy)
set(clean "")
while(TRUE)
  string(FIND "${src}" "/*" a)
  if(a LESS 0)
    string(APPEND clean "${src}")
    break()
  endif()
  string(SUBSTRING "${src}" 0 ${a} head)
  string(APPEND clean "${head} ")
  math(EXPR a2 "${a} + 2")
  string(SUBSTRING "${src}" ${a2} -1 src)
  string(FIND "${src}" "*/" b)
  if(b LESS 0)
    message(FATAL_ERROR "${HEADER}: unterminated comment")
  endif()
  math(EXPR b2 "${b} + 2")
  string(SUBSTRING "${src}" ${b2} -1 src)
endwhile()
string(REGEX REPLACE "//[^\n]*" "" clean "${clean}")

# ---- integer constants: #define EPI_X <value> (EPI_API is the visibility macro)
string(REGEX MATCHALL "#[ \t]*define[ \t]+EPI_[A-Z0-9_]+[ \t]+[^\n]+" defines "${clean}")
set(constants "")
foreach(d IN LISTS defines)
  string(REGEX REPLACE "^#[ \t]*define[ \t]+(EPI_[A-Z0-9_]+).*$" "\\1" name "${d}")
  if(NOT name STREQUAL "EPI_API")
    list(APPEND constants "${name}")
  endif()
endforeach()
list(REMOVE_DUPLICATES constants)

# ---- drop preprocessor lines, collapse white space
string(REGEX REPLACE "\n[ \t]*#[^\n]*" "\n" clean "\n${clean}")
string(REGEX REPLACE "[ \t\r\n]+" " " clean "${clean}")
string(REPLACE " (" "(" clean "${clean}")
string(REPLACE "( " "(" clean "${clean}")
string(REPLACE " )" ")" clean "${clean}")
string(REPLACE " ," "," clean "${clean}")
string(REPLACE ";" "@" clean "${clean}") # ';' separates CMake list items

function(epi_camel name first_upper out)
  string(REPLACE "_" ";" parts "${name}")
  set(res "")
  set(i 0)
  foreach(p IN LISTS parts)
    if(p STREQUAL "")
      continue()
    endif()
    if(i EQUAL 0 AND NOT first_upper)
      string(APPEND res "${p}")
    else()
      string(SUBSTRING "${p}" 0 1 c)
      string(TOUPPER "${c}" c)
      string(SUBSTRING "${p}" 1 -1 rest)
      string(APPEND res "${c}${rest}")
    endif()
    math(EXPR i "${i} + 1")
  endforeach()
  set(${out} "${res}" PARENT_SCOPE)
endfunction()

set(gen "/* Generated from include/epipolar.h by bindings/swig/gen_swig.cmake: do not edit. */\n\n")

# ---- enums, read line by line from the original text to keep the comment
# of each item (a "/** */" line before it, or a "/* */" after it on its line)
file(READ "${HEADER}" raw)
string(REPLACE ";" "@SC@" raw "${raw}")
string(REPLACE "[" "@LB@" raw "${raw}")
string(REPLACE "]" "@RB@" raw "${raw}")
string(REPLACE "\n" ";" lines "${raw}")
set(enum_names "")
set(cur "")
set(doc_target "")   # where comment text goes: "" (dropped), "next" or an item name
set(in_comment FALSE)
set(pending_doc "")
foreach(line IN LISTS lines)
  string(REPLACE "@SC@" ";" line "${line}")
  string(REPLACE "@LB@" "[" line "${line}")
  string(REPLACE "@RB@" "]" line "${line}")
  if(cur STREQUAL "")
    if(line MATCHES "^[ \t]*(typedef[ \t]+)?enum[ \t]+(epi_[a-z0-9_]+)[ \t]*{")
      set(cur "${CMAKE_MATCH_2}")
      list(APPEND enum_names "${cur}")
      set(items_${cur} "")
      set(pending_doc "")
      set(in_comment FALSE)
    endif()
    continue()
  endif()
  set(text "")
  if(in_comment)
    set(text "${line}")
  elseif(line MATCHES "^[ \t]*}")
    set(cur "")
    continue()
  elseif(line MATCHES "^[ \t]*/\\*\\*(.*)$")
    set(doc_target "next")
    set(pending_doc "")
    set(text "${CMAKE_MATCH_1}")
    set(in_comment TRUE)
  elseif(line MATCHES "^[ \t]*/\\*(.*)$")
    set(doc_target "")
    set(text "${CMAKE_MATCH_1}")
    set(in_comment TRUE)
  elseif(line MATCHES "^[ \t]*(EPI_[A-Z0-9_]+)[ \t]*=[ \t]*(-?[0-9]+)[ \t]*,?[ \t]*(.*)$")
    set(item "${CMAKE_MATCH_1}")
    set(value_${item} "${CMAKE_MATCH_2}")
    set(rest "${CMAKE_MATCH_3}")
    list(APPEND items_${cur} "${item}")
    set(doc_${item} "${pending_doc}")
    set(pending_doc "")
    if(rest MATCHES "^/\\*(.*)$")
      set(doc_target "${item}")
      set(doc_${item} "")
      set(text "${CMAKE_MATCH_1}")
      set(in_comment TRUE)
    endif()
  elseif(line MATCHES "^[ \t]*EPI_")
    message(FATAL_ERROR "gen_swig.cmake: enum ${cur}: an item needs an explicit integer value: '${line}'")
  endif()
  if(in_comment)
    string(FIND "${text}" "*/" close)
    if(close GREATER_EQUAL 0)
      string(SUBSTRING "${text}" 0 ${close} text)
      set(in_comment FALSE)
    endif()
    string(STRIP "${text}" text)
    if(text MATCHES "^\\*+(.*)$") # continuation line " * ..."
      string(STRIP "${CMAKE_MATCH_1}" text)
    endif()
    if(doc_target STREQUAL "next")
      string(APPEND pending_doc " ${text}")
    elseif(NOT doc_target STREQUAL "")
      string(APPEND doc_${doc_target} " ${text}")
    endif()
  endif()
endforeach()

string(APPEND gen "/* enums */\n")
foreach(ename IN LISTS enum_names)
  string(REGEX REPLACE "^epi_" "" short "${ename}")
  epi_camel("${short}" TRUE camel_${ename})
  string(APPEND gen "%epi_enum(${ename}, ${camel_${ename}})\n")
  set(items ${items_${ename}})
  list(GET items 0 prefix)
  foreach(it IN LISTS items)
    string(LENGTH "${prefix}" plen)
    string(SUBSTRING "${it}" 0 ${plen} head)
    while(NOT head STREQUAL prefix)
      math(EXPR plen "${plen} - 1")
      string(SUBSTRING "${prefix}" 0 ${plen} prefix)
      string(SUBSTRING "${it}" 0 ${plen} head)
    endwhile()
  endforeach()
  if(NOT prefix MATCHES "_$")
    string(REGEX REPLACE "[^_]+$" "" prefix "${prefix}") # cut back to a whole word
  endif()
  string(LENGTH "${prefix}" plen)
  foreach(it IN LISTS items)
    string(SUBSTRING "${it}" ${plen} -1 item_short)
    if(NOT item_short MATCHES "^[A-Z][A-Z0-9_]*$")
      set(item_short "${it}")
    endif()
    set(short_${it} "${item_short}")
    string(APPEND gen "%epi_enum_item(${it}, ${item_short})\n")
  endforeach()
endforeach()

# ---- Java enums (SWIG cannot make them: it keeps C scoping for C enum
# items even after a %rename, so FmatMethod.LS and FmatInit.LS would clash,
# swig/swig#2971). One file per enum, with the header's comments as javadoc.
function(epi_javadoc text out)
  string(STRIP "${text}" text)
  string(REPLACE "&" "&amp;" text "${text}")
  string(REPLACE "<" "&lt;" text "${text}")
  string(REPLACE ">" "&gt;" text "${text}")
  string(REPLACE "@" "&#64;" text "${text}")
  string(REPLACE "\\" "&#92;" text "${text}")
  string(REPLACE "*/" "*&#47;" text "${text}")
  set(${out} "${text}" PARENT_SCOPE)
endfunction()
if(JAVA_DIR)
  foreach(ename IN LISTS enum_names)
    set(cls "${camel_${ename}}")
    set(j "// Generated from include/epipolar.h by bindings/swig/gen_swig.cmake: do not edit.\n")
    string(APPEND j "package ${JAVA_PACKAGE};\n\n/** The C enum {@code ${ename}} of epipolar.h. */\npublic enum ${cls} {\n")
    set(items ${items_${ename}})
    list(LENGTH items nitems)
    set(k 0)
    foreach(it IN LISTS items)
      math(EXPR k "${k} + 1")
      epi_javadoc("${doc_${it}}" d)
      if(d STREQUAL "")
        set(d "${it}")
      else()
        set(d "${it}: ${d}")
      endif()
      if(k EQUAL nitems)
        set(sep ";")
      else()
        set(sep ",")
      endif()
      string(APPEND j "  /** ${d} */\n  ${short_${it}}(${value_${it}})${sep}\n")
    endforeach()
    string(APPEND j "
  private final int value;

  ${cls}(int value) {
    this.value = value;
  }

  /** @return the C value of this constant. */
  public int value() {
    return value;
  }

  /**
   * @param value a C value
   * @return the constant with that value
   * @throws IllegalArgumentException if there is none
   */
  public static ${cls} of(int value) {
    for (${cls} c : values()) {
      if (c.value == value) {
        return c;
      }
    }
    throw new IllegalArgumentException(\"no ${ename} value \" + value);
  }
}
")
    file(WRITE "${JAVA_DIR}/${cls}.java" "${j}")
  endforeach()
endif()

string(APPEND gen "\n/* constants */\n")
foreach(c IN LISTS constants)
  string(REGEX REPLACE "^EPI_" "" cshort "${c}")
  string(APPEND gen "%epi_constant(${c}, ${cshort})\n")
endforeach()

# ---- handles
string(REGEX MATCHALL "typedef struct epi_[a-z0-9]+ epi_[a-z0-9]+ ?@" tds "${clean}")
set(handles "")
foreach(td IN LISTS tds)
  string(REGEX REPLACE "^typedef struct (epi_[a-z0-9]+) (epi_[a-z0-9]+) ?@$" "\\1;\\2" pair "${td}")
  list(GET pair 0 s)
  list(GET pair 1 t)
  if(s STREQUAL t)
    list(APPEND handles "${s}")
  endif()
endforeach()

# ---- functions
string(REGEX MATCHALL "EPI_API [^@]*" decls "${clean}")
set(free_functions "")
foreach(h IN LISTS handles)
  set(methods_${h} "")
  set(has_create_${h} FALSE)
  set(has_free_${h} FALSE)
  set(has_last_message_${h} FALSE)
endforeach()
foreach(d IN LISTS decls)
  string(STRIP "${d}" d)
  if(NOT d MATCHES "^EPI_API (.*[ *])(epi_[a-z0-9_]+)\\((.*)\\)$")
    message(FATAL_ERROR "gen_swig.cmake: cannot parse declaration '${d}'")
  endif()
  set(ret "${CMAKE_MATCH_1}")
  set(fname "${CMAKE_MATCH_2}")
  set(args "${CMAKE_MATCH_3}")
  string(STRIP "${ret}" ret)
  set(owner "")
  foreach(h IN LISTS handles)
    string(LENGTH "${h}_" hl)
    string(SUBSTRING "${fname}" 0 ${hl} fh)
    if(fh STREQUAL "${h}_")
      set(owner "${h}")
      string(SUBSTRING "${fname}" ${hl} -1 verb)
    endif()
  endforeach()
  if(owner STREQUAL "")
    string(REGEX REPLACE "^epi_" "" snake "${fname}")
    epi_camel("${snake}" FALSE camel)
    string(APPEND free_functions "%epi_function(${fname}, ${camel}, ${snake})\n")
    continue()
  endif()
  if(verb STREQUAL "create")
    set(has_create_${owner} TRUE)
    continue()
  elseif(verb STREQUAL "free")
    set(has_free_${owner} TRUE)
    continue()
  endif()
  if(verb STREQUAL "last_message")
    set(has_last_message_${owner} TRUE)
  endif()
  epi_camel("${verb}" FALSE camel)
  string(REGEX REPLACE "^epi_" "" oshort "${owner}")
  if(ret STREQUAL "epi_status")
    set(ret "epi_swig_${oshort}_status") # its typemap reads the handle's message
  endif()
  if(args MATCHES "^(const )?${owner} \\*[a-z0-9_]+(, ?(.*))?$")
    set(rest "${CMAKE_MATCH_3}")
    if(rest STREQUAL "")
      set(rest "void")
    endif()
    string(APPEND methods_${owner} "  ${ret} ${verb}(${rest});\n")
  else()
    # no handle argument: a static method of the class (epi_fmat_param_bounds)
    if(ret STREQUAL "epi_swig_${oshort}_status")
      set(ret "epi_status")
    endif()
    string(APPEND methods_${owner} "  static ${ret} ${verb}(${args});\n")
  endif()
  string(APPEND gen_methods_${owner} "%epi_method(${owner}, ${verb}, ${camel}, ${fname})\n")
endforeach()

string(APPEND gen "\n/* free functions */\n${free_functions}")
foreach(h IN LISTS handles)
  if(NOT has_create_${h} OR NOT has_free_${h} OR NOT has_last_message_${h})
    message(FATAL_ERROR "gen_swig.cmake: handle ${h} needs ${h}_create, ${h}_free and ${h}_last_message")
  endif()
  string(REGEX REPLACE "^epi_" "" hshort "${h}")
  epi_camel("${hshort}" TRUE hcamel)
  string(APPEND gen "\n/* handle ${h} */\n%epi_handle(${h}, ${hcamel}, ${h}_create, ${h}_free, ${h}_last_message, epi_swig_${hshort}_status)\n")
  string(APPEND gen "${gen_methods_${h}}")
  string(APPEND gen "%extend ${h} {\n${methods_${h}}}\n")
endforeach()

file(WRITE "${OUTPUT}" "${gen}")
