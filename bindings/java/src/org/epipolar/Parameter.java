// SPDX-License-Identifier: BSD-3-Clause
package org.epipolar;

import java.util.ArrayList;
import java.util.Collections;
import java.util.LinkedHashMap;
import java.util.List;
import java.util.Locale;
import java.util.Map;
import java.util.Objects;

/**
 * One parameter of a handle as the library reports it ({@code epi_<handle>_param_info} and {@code
 * _param_choice}): its name ({@code "max_iter"}), kind, default, bounds, doc and, for an ENUM, its named
 * choices. {@link FundamentalEstimator#set(String, Object)} and {@link Reconstruction#set(String,
 * Object)} use it to take options by name, so a parameter added to the library is an option in Java
 * without any change to this package.
 */
public final class Parameter {
  /** The parameters of {@code epi_fmat}, in header order. */
  static final List<Parameter> FMAT = Collections.unmodifiableList(read(false));
  /** The parameters of {@code epi_recon}, in header order. */
  static final List<Parameter> RECON = Collections.unmodifiableList(read(true));

  private final String name;
  private final int key;
  private final ParamKind kind;
  private final double defaultValue;
  private final double lo;
  private final double hi;
  private final String doc;
  private final Map<String, Double> choices;

  private Parameter(String name, int key, ParamKind kind, double defaultValue, double lo, double hi, String doc,
      Map<String, Double> choices) {
    this.name = name;
    this.key = key;
    this.kind = kind;
    this.defaultValue = defaultValue;
    this.lo = lo;
    this.hi = hi;
    this.doc = doc;
    this.choices = Collections.unmodifiableMap(choices);
  }

  private static List<Parameter> read(boolean recon) {
    long n = recon ? ReconHandle.paramCount() : FmatHandle.paramCount();
    List<Parameter> out = new ArrayList<>();
    for (long i = 0; i < n; i++) {
      int[] key = new int[1];
      String[] name = new String[1];
      String[] doc = new String[1];
      int[] kind = new int[1];
      double[] def = new double[1];
      double[] lo = new double[1];
      double[] hi = new double[1];
      if (recon) {
        ReconHandle.paramKey(i, key);
        ReconHandle.paramInfo(ReconParam.of(key[0]), name, kind, def, lo, hi, doc);
      } else {
        FmatHandle.paramKey(i, key);
        FmatHandle.paramInfo(FmatParam.of(key[0]), name, kind, def, lo, hi, doc);
      }
      Map<String, Double> choices = new LinkedHashMap<>();
      if (kind[0] == ParamKind.ENUM.value()) {
        for (long c = 0; ; c++) {
          String[] cname = new String[1];
          double[] cvalue = new double[1];
          try {
            if (recon) {
              ReconHandle.paramChoice(ReconParam.of(key[0]), c, cname, cvalue, null);
            } else {
              FmatHandle.paramChoice(FmatParam.of(key[0]), c, cname, cvalue, null);
            }
          } catch (EpipolarException e) {
            break; // past the last choice
          }
          choices.put(cname[0], cvalue[0]);
        }
      }
      out.add(new Parameter(name[0], key[0], ParamKind.of(kind[0]), def[0], lo[0], hi[0], doc[0], choices));
    }
    return out;
  }

  /** Choice and parameter names compare in lower case, with '-' and '_' the same. */
  private static String canonical(String s) {
    return s.toLowerCase(Locale.ROOT).replace('-', '_');
  }

  static Parameter find(List<Parameter> params, String name) {
    Objects.requireNonNull(name, "name");
    for (Parameter p : params) {
      if (p.name.equals(canonical(name))) {
        return p;
      }
    }
    List<String> names = new ArrayList<>();
    for (Parameter p : params) {
      names.add(p.name);
    }
    throw new IllegalArgumentException("unknown option '" + name + "'; valid options are: " + names);
  }

  /**
   * The C value of {@code value} for this parameter: a choice name (ENUM), a Boolean (FLAG) or a number;
   * the library judges the range.
   *
   * @param value a String, Boolean or Number
   * @return the double to pass to set_param
   * @throws IllegalArgumentException if the value has the wrong type or names no choice
   */
  double encode(Object value) {
    Objects.requireNonNull(value, name);
    if (value instanceof String) {
      Double v = null;
      for (Map.Entry<String, Double> c : choices.entrySet()) {
        if (c.getKey().equals(canonical((String) value))) {
          v = c.getValue();
        }
      }
      if (v == null) {
        throw new IllegalArgumentException(
            name + " must be one of " + choices.keySet() + ", got '" + value + "'");
      }
      return v;
    }
    if (value instanceof Boolean) {
      if (kind != ParamKind.FLAG) {
        throw new IllegalArgumentException(name + " is not a flag: give a number");
      }
      return ((Boolean) value) ? 1 : 0;
    }
    if (value instanceof Number) {
      return ((Number) value).doubleValue();
    }
    throw new IllegalArgumentException(name + ": cannot use a " + value.getClass().getName());
  }

  /**
   * The Java value of a C value: the choice name (ENUM), a Boolean (FLAG), a Long (INTEGER) or a Double.
   */
  Object decode(double v) {
    switch (kind) {
      case ENUM:
        for (Map.Entry<String, Double> c : choices.entrySet()) {
          if (c.getValue() == v) {
            return c.getKey();
          }
        }
        return (long) v;
      case FLAG:
        return v != 0;
      case INTEGER:
        return (long) v;
      default:
        return v;
    }
  }

  /** @return the lower_snake_case name ("max_iter"). */
  public String name() {
    return name;
  }

  /** @return the C key (a value of FmatParam or ReconParam). */
  public int key() {
    return key;
  }

  /** @return how values are checked. */
  public ParamKind kind() {
    return kind;
  }

  /** @return the default (the C value). */
  public double defaultValue() {
    return defaultValue;
  }

  /** @return the inclusive lower bound. */
  public double lo() {
    return lo;
  }

  /** @return the inclusive upper bound. */
  public double hi() {
    return hi;
  }

  /** @return the one-line doc. */
  public String doc() {
    return doc;
  }

  /** @return {name: value} of an ENUM parameter in the library's order (empty otherwise). */
  public Map<String, Double> choices() {
    return choices;
  }

  @Override
  public String toString() {
    return name + " (" + kind + ", default " + decode(defaultValue) + ")";
  }
}
