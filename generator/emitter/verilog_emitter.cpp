#include "emitter/verilog_emitter.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "common/number_format.hpp"
#include "emitter/template_render.hpp"

namespace flcgen {

namespace {

using kainjow::mustache::data;
using kainjow::mustache::list;
using kainjow::mustache::partial;

// The width of the final sum of the first axis: omega is its bits [48:33]. Computed modulo
// 2^49, as the C's (int16_t) cast of the same sum is modulo 2^16.
constexpr int kSumBits = 49;

int unsigned_bits(std::uint64_t max) {
  int w = 1;
  while (w < 64 && (max >> w) != 0) ++w;
  return w;
}

int signed_bits(std::int64_t lo, std::int64_t hi) {
  int w = 1;
  while (w < 63 && (lo < -(std::int64_t{1} << (w - 1)) || hi > (std::int64_t{1} << (w - 1)) - 1)) ++w;
  return w;
}

struct Range {
  std::int64_t lo = std::numeric_limits<std::int64_t>::max(), hi = std::numeric_limits<std::int64_t>::min();
  void add(std::int64_t v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  int bits() const { return signed_bits(lo, hi); }
};

std::string lit_u(int width, std::uint64_t value) { return std::to_string(width) + "'d" + std::to_string(value); }

std::string lit_s(int width, std::int64_t value) {
  if (value < 0) return "-" + std::to_string(width) + "'sd" + std::to_string(-value);
  return std::to_string(width) + "'sd" + std::to_string(value);
}

std::string range_of(int width) { return "[" + std::to_string(width - 1) + ":0]"; }

// value * 2^shift as a signed operand of exactly `width` bits (sign-extended or cut modulo
// 2^width): Verilog's <<< would leave the width to the context and Verilator -Wall objects.
std::string shifted(const std::string& name, int bits, int shift, int width) {
  const std::string zeros = std::to_string(shift) + "'d0";
  if (bits + shift == width) return "$signed({" + name + ", " + zeros + "})";
  if (bits + shift > width)
    return "$signed({" + name + "[" + std::to_string(width - shift - 1) + ":0], " + zeros + "})";
  const std::string sign = name + "[" + std::to_string(bits - 1) + "]";
  return "$signed({{" + std::to_string(width - bits - shift) + "{" + sign + "}}, " + name + ", " + zeros + "})";
}

// x * 2^shift sign-extended to `width` bits (shift may be 0).
std::string scaled(const std::string& name, int bits, int shift, int width) {
  if (shift > 0) return shifted(name, bits, shift, width);
  if (bits == width) return name;
  return "$signed({{" + std::to_string(width - bits) + "{" + name + "[" + std::to_string(bits - 1) + "]}}, " + name + "})";
}

// x * constant as a balanced tree of shifted adds and subtracts, one per non-zero digit of the
// constant's canonical signed-digit form: synthesis builds an array multiplier for a constant
// operand, a ripple of adders much slower than this tree on an FPGA without DSPs.
std::string constant_product(const std::string& name, int bits, std::int64_t constant, int width) {
  std::vector<std::string> terms;
  std::vector<bool> negative;
  std::int64_t rest = constant;
  for (int k = 0; rest != 0; ++k, rest /= 2) {
    if ((rest & 1) == 0) continue;
    const int digit = (rest & 3) == 3 ? -1 : 1;  // ...11 -> -1 and a carry: no two adjacent digits
    terms.push_back(scaled(name, bits, k, width));
    negative.push_back(digit < 0);
    rest -= digit;
  }
  if (terms.empty()) return std::to_string(width) + "'sd0";
  // Pair neighbours level by level; a negative term is subtracted from its partner.
  std::vector<std::pair<std::string, bool>> level;
  for (size_t i = 0; i < terms.size(); ++i) level.emplace_back(terms[i], negative[i]);
  while (level.size() > 1) {
    std::vector<std::pair<std::string, bool>> next;
    for (size_t i = 0; i + 1 < level.size(); i += 2) {
      const auto& [x, x_negative] = level[i];
      const auto& [y, y_negative] = level[i + 1];
      if (x_negative && y_negative) next.emplace_back("(" + x + " + " + y + ")", true);
      else if (x_negative) next.emplace_back("(" + y + " - " + x + ")", false);
      else if (y_negative) next.emplace_back("(" + x + " - " + y + ")", false);
      else next.emplace_back("(" + x + " + " + y + ")", false);
    }
    if (level.size() % 2 == 1) next.push_back(level.back());
    level = std::move(next);
  }
  const std::string sum = level.front().first;
  return level.front().second ? "-" + sum : sum;
}

// A ROM word: fields appended most significant first, printed in hex.
class Word {
 public:
  void append(std::int64_t value, int width) {
    for (int b = width - 1; b >= 0; --b) bits_.push_back(((static_cast<std::uint64_t>(value) >> b) & 1u) != 0);
  }
  size_t width() const { return bits_.size(); }
  std::string hex() const {
    static const char digits[] = "0123456789abcdef";
    std::string out;
    const size_t lead = bits_.size() % 4 == 0 ? 4 : bits_.size() % 4;
    for (size_t i = 0; i < bits_.size();) {
      const size_t n = out.empty() ? lead : 4;
      unsigned nibble = 0;
      for (size_t k = 0; k < n; ++k) nibble = (nibble << 1) | (bits_[i++] ? 1u : 0u);
      out += digits[nibble];
    }
    return std::to_string(bits_.size()) + "'h" + out;
  }

 private:
  std::vector<bool> bits_;
};

// One axis in hardware. Knots axis: the cell comes from a map over absolute bins of 2^bin_shift
// codes (the top bits of the clamped code, so no subtraction before the map) and one comparison
// with the next knot; the fraction is the model's reciprocal product. Uniform axis: a shift and
// a mask of the code's distance from min_code.
struct AxisPlan {
  int cell_bits = 1, t_bits = 1;
  std::int64_t t_max = 0;
  int bin_bits = 0;
  std::vector<int> bin_cell;  // per absolute bin: the cell of its first code inside the range
  std::vector<std::int64_t> bin_split, bin_base;  // per bin: its knot's low bits; its first code's offset
  int low_bits = 1;
  int offset_bits = 1, recip_bits = 1, fraction_shift = 0, product_bits = 0;
};

AxisPlan plan_axis(const FixedAxis& axis, const fixed::Axis& view) {
  AxisPlan plan;
  const int cells = static_cast<int>(axis.knots.size()) - 1;
  plan.cell_bits = unsigned_bits(static_cast<std::uint64_t>(cells - 1));
  std::vector<fixed::Cell> located;
  for (std::int32_t x = axis.min_code; x <= axis.max_code; ++x) {
    located.push_back(fixed::locate(view, x, axis.fraction_bits));
    if (located.back().fraction < 0) throw std::logic_error("verilog: a negative cell fraction");
    plan.t_max = std::max(plan.t_max, located.back().fraction);
  }
  plan.t_bits = unsigned_bits(static_cast<std::uint64_t>(plan.t_max));
  // A uniform axis's fraction is the mask's bits shifted up: always F bits wide.
  if (axis.uniform) {
    if (axis.cell_shift > 0) plan.t_bits = axis.fraction_bits;
    return plan;
  }

  std::int32_t widest = 0;
  for (int c = 0; c < cells; ++c) widest = std::max(widest, axis.knots[c + 1] - axis.knots[c]);
  plan.offset_bits = unsigned_bits(static_cast<std::uint64_t>(widest));
  plan.bin_bits = 16 - axis.bin_shift;
  plan.low_bits = std::max(axis.bin_shift, 1);
  const std::int64_t low_mask = (std::int64_t{1} << axis.bin_shift) - 1, offset_mask = (std::int64_t{1} << plan.offset_bits) - 1;
  for (std::int32_t j = 0; j < (1 << plan.bin_bits); ++j) {
    const std::int32_t first = -32768 + (j << axis.bin_shift);
    const int cell = fixed::locate(view, std::clamp(first, axis.min_code, axis.max_code), axis.fraction_bits).index;
    const std::int32_t next_knot = axis.knots[static_cast<size_t>(cell) + 1];
    plan.bin_cell.push_back(cell);
    // No knot inside the bin (or a bin past the range, which the clamp overrides): all ones,
    // which the low bits never exceed.
    const std::int64_t split = next_knot - first;
    plan.bin_split.push_back(split >= 0 && split <= low_mask ? split : low_mask);
    plan.bin_base.push_back((first - axis.knots[static_cast<size_t>(cell)]) & offset_mask);
  }
  plan.recip_bits = unsigned_bits(*std::max_element(axis.reciprocals.begin(), axis.reciprocals.end()));
  plan.fraction_shift = axis.reciprocal_shift - axis.fraction_bits;
  plan.product_bits = plan.fraction_shift + plan.t_bits;
  // The hardware's cell search differs from the model's; prove it equal on every code.
  for (std::int32_t x = axis.min_code; x <= axis.max_code; ++x) {
    const size_t bin = static_cast<size_t>((x + 32768) >> axis.bin_shift);
    const std::int64_t low = (x + 32768) & low_mask;
    const bool step = low > plan.bin_split[bin];
    const int c = plan.bin_cell[bin] + (step ? 1 : 0);
    const std::int64_t offset = step ? low - plan.bin_split[bin] : (plan.bin_base[bin] + low) & offset_mask;
    if (offset != x - axis.knots[static_cast<size_t>(c)])
      throw std::logic_error("verilog: the offset of input '" + axis.name + "' disagrees at code " + std::to_string(x));
    const std::uint64_t product = static_cast<std::uint64_t>(offset) * axis.reciprocals[static_cast<size_t>(c)] +
                                  (std::uint64_t{1} << (plan.fraction_shift - 1));
    const fixed::Cell& want = located[static_cast<size_t>(x - axis.min_code)];
    if (c != want.index || static_cast<std::int64_t>(product >> plan.fraction_shift) != want.fraction ||
        product >= (std::uint64_t{1} << plan.product_bits))
      throw std::logic_error("verilog: the bin map of input '" + axis.name + "' disagrees with the model at code " +
                             std::to_string(x));
  }
  return plan;
}

// The table as a ROM over cell tuples: each word holds the lower corner and the differences
// the blends multiply, so no subtraction comes before a multiplier.
struct RomPlan {
  std::vector<std::string> field_names;  // most significant first
  std::vector<int> field_bits;
  std::vector<std::vector<std::int64_t>> words;  // per address; empty for a padding address
  std::vector<std::string> notes;
  size_t address_bits = 0;
};

// Corner values of one cell tuple: z[corner], corner bits as in fixed_model.hpp (axis 0 the MSB).
std::vector<std::int64_t> corners_of(const ResolvedModel& model, const std::vector<int>& cell) {
  const size_t n = model.axes.size();
  std::vector<std::int64_t> z;
  for (size_t corner = 0; corner < (size_t{1} << n); ++corner) {
    size_t offset = 0;
    for (size_t a = 0; a < n; ++a)
      offset += (static_cast<size_t>(cell[a]) + ((corner >> (n - 1 - a)) & 1u)) * static_cast<size_t>(model.axes[a].stride);
    z.push_back(model.table[offset]);
  }
  return z;
}

std::vector<std::int64_t> rom_fields(const std::vector<std::int64_t>& z) {
  switch (z.size()) {
    case 2: return {z[0], z[1] - z[0]};
    case 4: return {z[0], z[1] - z[0], z[2] - z[0], z[3] - z[2] - z[1] + z[0]};
    default:
      return {z[0], z[1] - z[0], z[2] - z[0], z[3] - z[2] - z[1] + z[0],
              z[4], z[5] - z[4], z[6] - z[4], z[7] - z[6] - z[5] + z[4]};
  }
}

// Bounds of the blends' intermediate sums, over every cell and both ends of every fraction's
// range (each sum is multilinear in the fractions, and rounding is monotone).
struct BlendBounds {
  Range e;                         // 2 inputs: b - a
  Range a, da, x, db;              // 3 inputs: last-axis sums, their differences, middle sums, b1 - b0
};

}  // namespace

VerilogPipeline verilog_pipeline(const ResolvedModel& model, const VerilogOptions& options) {
  VerilogPipeline p;
  const size_t n = model.axes.size();
  p.stages.push_back("locate");
  p.stages.push_back("fraction");
  for (size_t a = n; a-- > 0;) p.stages.push_back("blend " + model.axes[a].name);
  p.stages.push_back("wheel products");
  p.stages.push_back("kinematics");
  p.max_latency = static_cast<int>(p.stages.size());
  p.min_latency = 2;  // the fraction (the ROM's read register) and the outputs are always registered
  p.latency = options.latency == 0 ? p.max_latency : options.latency;
  if (p.latency < p.min_latency || p.latency > p.max_latency)
    throw std::invalid_argument("generate: --latency " + std::to_string(options.latency) + " is outside " +
                                std::to_string(p.min_latency) + " to " + std::to_string(p.max_latency) +
                                " for a controller of " + std::to_string(n) + " input" + (n == 1 ? "" : "s"));
  p.registered.assign(p.stages.size(), true);
  // Boundaries dropped first when fewer clocks are asked for (the order that cost the least
  // Fmax on the iCE40, docs/fpga.md): the wheel products join the sums and saturation, the
  // locate stage joins the fraction's multiplier, omega's rounding joins the wheel products,
  // then the blends merge.
  const size_t last = p.stages.size() - 1;
  std::vector<size_t> drop_order = {last - 1, 0, last - 2};
  for (size_t s = 2; s + 3 < p.stages.size(); ++s) drop_order.push_back(s);
  for (int k = 0; k < p.max_latency - p.latency; ++k) p.registered[drop_order[static_cast<size_t>(k)]] = false;
  return p;
}

std::vector<GeneratedFile> emit_verilog_sources(const ResolvedModel& model, const Spec& spec, const VerilogOptions& options) {
  const VerilogPipeline pipeline = verilog_pipeline(model, options);
  const FixedController controller(model);
  const size_t n = model.axes.size();
  const FixedKinematicsInfo& k = model.kinematics;
  const bool separate_velocity = k.velocity_axis < 0;

  std::vector<AxisPlan> plans;
  for (size_t a = 0; a < n; ++a) plans.push_back(plan_axis(model.axes[a], controller.controller().axes[a]));

  // The ROM.
  RomPlan rom;
  if (n == 1) rom.field_names = {"z0", "d1"};
  if (n == 2) rom.field_names = {"z00", "d01", "d10", "d11"};
  if (n == 3) rom.field_names = {"z000", "d001", "d010", "d011", "z100", "d101", "d110", "d111"};
  for (const AxisPlan& plan : plans) rom.address_bits += static_cast<size_t>(plan.cell_bits);
  std::vector<Range> field_ranges(rom.field_names.size());
  std::vector<std::vector<std::int64_t>> cell_fields;  // per valid tuple, for the bounds
  for (size_t address = 0; address < (size_t{1} << rom.address_bits); ++address) {
    std::vector<int> cell(n);
    bool valid = true;
    size_t shift = rom.address_bits;
    for (size_t a = 0; a < n; ++a) {
      shift -= static_cast<size_t>(plans[a].cell_bits);
      cell[a] = static_cast<int>((address >> shift) & ((size_t{1} << plans[a].cell_bits) - 1));
      valid = valid && cell[a] + 1 < static_cast<int>(model.axes[a].knots.size());
    }
    if (!valid) {
      rom.words.emplace_back();
      rom.notes.emplace_back("unreachable");
      continue;
    }
    const std::vector<std::int64_t> fields = rom_fields(corners_of(model, cell));
    for (size_t f = 0; f < fields.size(); ++f) field_ranges[f].add(fields[f]);
    rom.words.push_back(fields);
    cell_fields.push_back(fields);
    std::string note;
    for (size_t a = 0; a < n; ++a)
      note += (a ? ", " : "") + model.axes[a].name + " " +
              format_fixed(from_code(model.axes[a].knots[static_cast<size_t>(cell[a])], model.axes[a].format), 4) + ".." +
              format_fixed(from_code(model.axes[a].knots[static_cast<size_t>(cell[a]) + 1], model.axes[a].format), 4);
    rom.notes.push_back(note);
  }
  for (const Range& r : field_ranges) rom.field_bits.push_back(r.bits());

  // Bounds of the blends, at the ends of every fraction's range.
  BlendBounds bounds;
  const auto t_ends = [&](size_t a) { return std::vector<std::int64_t>{0, plans[a].t_max}; };
  for (const std::vector<std::int64_t>& f : cell_fields) {
    if (n == 2) {
      for (std::int64_t t1 : t_ends(1)) bounds.e.add(f[2] * 65536 + f[3] * t1);
    }
    if (n == 3) {
      for (std::int64_t t2 : t_ends(2)) {
        const std::int64_t a00 = f[0] * 65536 + f[1] * t2, da0 = f[2] * 65536 + f[3] * t2;
        const std::int64_t a10 = f[4] * 65536 + f[5] * t2, da1 = f[6] * 65536 + f[7] * t2;
        bounds.a.add(a00);
        bounds.a.add(a10);
        bounds.da.add(da0);
        bounds.da.add(da1);
        for (std::int64_t t1 : t_ends(1)) {
          const std::int64_t x0 = a00 * 65536 + da0 * t1 + 32768, x1 = a10 * 65536 + da1 * t1 + 32768;
          bounds.x.add(x0);
          bounds.x.add(x1);
          // b1 - b0 is within one of (x1 - x0) / 2^16 either way.
          bounds.db.add(((x1 - x0) >> 16) - 1);
          bounds.db.add(((x1 - x0) >> 16) + 2);
        }
      }
    }
  }

  data d;
  d.set("version", model.generator_version);
  d.set("spec_path", model.spec_path);
  d.set("spec_sha256", model.spec_sha256);
  d.set("spec_name", model.spec_name);
  d.set("prefix", model.prefix);
  d.set("grid_reason", model.grid_reason);
  d.set("one_axis", n == 1);
  d.set("two_axes", n == 2);
  d.set("three_axes", n == 3);
  d.set("interpolation_text", n == 1 ? "linear" : n == 2 ? "bilinear" : "trilinear");
  d.set("latency", std::to_string(pipeline.latency));
  d.set("latency_minus_one", std::to_string(pipeline.latency - 1));
  d.set("latency_range", range_of(pipeline.latency));
  d.set("latency_rest", std::to_string(pipeline.latency - 2));
  d.set("min_latency", std::to_string(pipeline.min_latency));
  d.set("max_latency", std::to_string(pipeline.max_latency));
  std::string stage_text;
  for (size_t s = 0; s < pipeline.stages.size(); ++s)
    stage_text += pipeline.stages[s] + (pipeline.registered[s] ? " | " : " + ");
  stage_text = stage_text.substr(0, stage_text.size() - 3);
  d.set("pipeline_text", stage_text);
  d.set("partial_cut", partial([] { return embedded_file("flc_cut.v"); }));

  // Ports.
  list ports;
  const auto add_port = [&](const std::string& name, const std::string& format, const std::string& note) {
    data p;
    p.set("name", name);
    p.set("format", format);
    p.set("note", note);
    ports.push_back(p);
  };
  list axes;
  std::string locate_d, locate_q, fraction_d, fraction_q;
  std::vector<std::string> locate_decl, fraction_decl;
  int locate_width = 0, fraction_width = 0;
  const auto add_signal = [](std::string& d_bus, std::string& q_bus, std::vector<std::string>& decl, int& width,
                             const std::string& name, int bits, bool is_signed, const std::string& d_name) {
    d_bus += (d_bus.empty() ? "" : ", ") + d_name;
    q_bus += (q_bus.empty() ? "" : ", ") + name;
    decl.push_back(std::string("wire ") + (is_signed ? "signed " : "") + range_of(bits) + " " + name + ";");
    width += bits;
  };
  for (size_t a = 0; a < n; ++a) {
    const FixedAxis& axis = model.axes[a];
    const AxisPlan& plan = plans[a];
    const std::string i = std::to_string(a);
    add_port(axis.name + "_q", axis.format.name() + " " + axis.unit,
             "[" + std::to_string(axis.min_code) + ", " + std::to_string(axis.max_code) + "] = [" +
                 format_fixed(from_code(axis.min_code, axis.format), 4) + ", " +
                 format_fixed(from_code(axis.max_code, axis.format), 4) + "]; codes beyond are clamped");
    data x;
    x.set("i", i);
    x.set("name", axis.name);
    x.set("port", axis.name + "_q");
    x.set("format", axis.format.name());
    x.set("unit", axis.unit);
    x.set("min_lit", lit_s(16, axis.min_code));
    x.set("max_lit", lit_s(16, axis.max_code));
    x.set("fraction_bits", std::to_string(axis.fraction_bits));
    x.set("cell_range", range_of(plan.cell_bits));
    x.set("t_range", range_of(plan.t_bits));
    x.set("t_bits", std::to_string(plan.t_bits));
    x.set("knots_grid", !axis.uniform);
    x.set("uniform_grid", axis.uniform);
    x.set("knot_count", std::to_string(axis.knots.size()));
    const int cells = static_cast<int>(axis.knots.size()) - 1;
    if (axis.uniform) {
      x.set("cell_shift", std::to_string(axis.cell_shift));
      const int s = axis.cell_shift;
      // d = x - min_code < 2^16; cell = d >> s; t = (d mod 2^s) << (F - s).
      x.set("cell_expr", s >= 16 ? lit_u(plan.cell_bits, 0)
                                 : "distance" + i + "[" + std::to_string(std::min(15, s + plan.cell_bits - 1)) + ":" +
                                       std::to_string(s) + "]");
      const int low = axis.fraction_bits - s;
      std::string t_expr = s == 0 ? lit_u(plan.t_bits, 0) : "distance" + i + "[" + std::to_string(s - 1) + ":0]";
      if (s > 0 && low > 0) t_expr = "{" + t_expr + ", " + lit_u(low, 0) + "}";
      x.set("t_expr", t_expr);
      x.set("distance_used_all", s + plan.cell_bits >= 16);
      add_signal(locate_d, locate_q, locate_decl, locate_width, "cell" + i, plan.cell_bits, false, "cell" + i + "_d");
      add_signal(locate_d, locate_q, locate_decl, locate_width, "t" + i + "_l", plan.t_bits, false, "t" + i + "_d");
      add_signal(fraction_d, fraction_q, fraction_decl, fraction_width, "t" + i, plan.t_bits, false, "t" + i + "_l");
    } else {
      x.set("bin_shift", std::to_string(axis.bin_shift));
      x.set("bin_range", range_of(plan.bin_bits));
      const std::string port = axis.name + "_q";
      x.set("bin_expr", axis.bin_shift == 15 ? "~" + port + "[15]"
                                              : "{~" + port + "[15], " + port + "[14:" + std::to_string(axis.bin_shift) + "]}");
      x.set("low_range", range_of(plan.low_bits));
      x.set("low_expr", axis.bin_shift == 0 ? std::string("1'b0") : port + "[" + std::to_string(axis.bin_shift - 1) + ":0]");
      const std::string pad = lit_u(plan.offset_bits - plan.low_bits, 0);
      x.set("low_wide", "{" + pad + ", low" + i + "}");
      x.set("offset_next_expr", "{" + pad + ", low" + i + " - split" + i + "}");
      x.set("split_default", lit_u(plan.low_bits, 0));
      x.set("base_default", lit_u(plan.offset_bits, 0));
      x.set("cell_first", lit_u(plan.cell_bits, 0));
      x.set("cell_last", lit_u(plan.cell_bits, static_cast<std::uint64_t>(cells - 1)));
      x.set("offset_zero", lit_u(plan.offset_bits, 0));
      x.set("offset_last", lit_u(plan.offset_bits, static_cast<std::uint64_t>(axis.max_code - axis.knots[static_cast<size_t>(cells - 1)])));
      x.set("recip_last", lit_u(plan.recip_bits, axis.reciprocals[static_cast<size_t>(cells - 1)]));
      list bins;
      for (size_t j = 0; j < plan.bin_cell.size(); ++j) {
        data b;
        b.set("index", lit_u(plan.bin_bits, j));
        b.set("cell", lit_u(plan.cell_bits, static_cast<std::uint64_t>(plan.bin_cell[j])));
        b.set("split", lit_u(plan.low_bits, static_cast<std::uint64_t>(plan.bin_split[j])));
        b.set("base", lit_u(plan.offset_bits, static_cast<std::uint64_t>(plan.bin_base[j])));
        b.set("first_code", std::to_string(-32768 + static_cast<int>(j << axis.bin_shift)));
        bins.push_back(b);
      }
      x.set("bins", bins);
      list cell_list;
      for (int c = 0; c < cells; ++c) {
        const size_t cu = static_cast<size_t>(c);
        data e;
        e.set("index", lit_u(plan.cell_bits, cu));
        e.set("next_index", lit_u(plan.cell_bits, static_cast<std::uint64_t>(std::min(c + 1, cells - 1))));
        e.set("knot_lo", lit_u(plan.offset_bits, static_cast<std::uint64_t>(axis.knots[cu]) & ((std::uint64_t{1} << plan.offset_bits) - 1)));
        e.set("knot_lo_code", std::to_string(axis.knots[cu]));
        e.set("knot_next_code", std::to_string(axis.knots[cu + 1]));
        e.set("knot_next", lit_s(16, axis.knots[cu + 1]));
        e.set("recip_lo", lit_u(plan.recip_bits, axis.reciprocals[cu]));
        e.set("recip_next", lit_u(plan.recip_bits, c + 1 < cells ? axis.reciprocals[cu + 1] : 0));
        cell_list.push_back(e);
      }
      x.set("cells", cell_list);
      x.set("cells_default", (1 << plan.cell_bits) != cells);
      x.set("offset_bits", std::to_string(plan.offset_bits));
      x.set("offset_range", range_of(plan.offset_bits));
      x.set("offset_low", std::to_string(plan.offset_bits - 1));
      x.set("knot_lo_default", lit_u(plan.offset_bits, 0));
      x.set("recip_range", range_of(plan.recip_bits));
      x.set("recip_default", lit_u(plan.recip_bits, 0));
      x.set("cell_default", lit_u(plan.cell_bits, 0));
      x.set("knot_next_default", lit_s(16, axis.max_code));
      x.set("reciprocal_shift", std::to_string(axis.reciprocal_shift));
      x.set("fraction_shift", std::to_string(plan.fraction_shift));
      x.set("product_range", range_of(plan.product_bits));
      x.set("product_top", std::to_string(plan.product_bits - 1));
      x.set("round_lit", lit_u(plan.product_bits, std::uint64_t{1} << (plan.fraction_shift - 1)));
      add_signal(locate_d, locate_q, locate_decl, locate_width, "cell" + i, plan.cell_bits, false, "cell" + i + "_d");
      add_signal(locate_d, locate_q, locate_decl, locate_width, "offset" + i, plan.offset_bits, false, "offset" + i + "_d");
      add_signal(locate_d, locate_q, locate_decl, locate_width, "recip" + i, plan.recip_bits, false, "recip" + i + "_d");
      add_signal(fraction_d, fraction_q, fraction_decl, fraction_width, "t" + i, plan.t_bits, false, "t" + i + "_d");
    }
    x.set("t_signed", "$signed({1'b0, t" + i + "})");
    axes.push_back(x);
  }
  if (separate_velocity)
    add_port("linear_velocity_q", k.velocity_format.name() + " m/s", "the v of the kinematics; not clamped");
  const std::string velocity_port = separate_velocity ? "linear_velocity_q" : model.axes[static_cast<size_t>(k.velocity_axis)].name + "_q";
  d.set("separate_velocity", separate_velocity);
  d.set("velocity_port", velocity_port);
  d.set("velocity_format", k.velocity_format.name());
  d.set("axes", axes);
  d.set("input_ports", ports);
  add_signal(locate_d, locate_q, locate_decl, locate_width, "velocity_l", 16, true, velocity_port);
  add_signal(fraction_d, fraction_q, fraction_decl, fraction_width, "velocity_f", 16, true, "velocity_l");

  // Cuts: a pipeline boundary, a register or a wire, as the pipeline says.
  const auto cut = [&](const std::string& name, size_t stage, const std::string& d_bus, const std::string& q_bus,
                       const std::vector<std::string>& decl, int width) {
    data c;
    c.set("name", name);
    c.set("stage", pipeline.stages[stage]);
    c.set("registered", pipeline.registered[stage]);
    c.set("width_range", range_of(width));
    c.set("d_bus", d_bus);
    c.set("q_bus", q_bus);
    list lines;
    for (const std::string& line : decl) {
      data l;
      l.set("line", line);
      lines.push_back(l);
    }
    c.set("declarations", lines);
    return c;
  };
  d.set("cut_locate", cut("locate", 0, locate_d, locate_q, locate_decl, locate_width));
  d.set("cut_fraction", cut("fraction", 1, fraction_d, fraction_q, fraction_decl, fraction_width));

  // The ROM.
  size_t rom_width = 0;
  for (int bits : rom.field_bits) rom_width += static_cast<size_t>(bits);
  list rom_words;
  for (size_t address = 0; address < rom.words.size(); ++address) {
    Word word;
    for (size_t f = 0; f < rom.field_bits.size(); ++f)
      word.append(rom.words[address].empty() ? 0 : rom.words[address][f], rom.field_bits[f]);
    data w;
    w.set("address", std::to_string(address));
    w.set("word", word.hex());
    std::string values;
    for (size_t f = 0; f < rom.field_names.size() && !rom.words[address].empty(); ++f)
      values += (f ? " " : "") + rom.field_names[f] + " " + std::to_string(rom.words[address][f]);
    w.set("note", rom.notes[address] + (values.empty() ? "" : ": " + values));
    rom_words.push_back(w);
  }
  d.set("rom_words", rom_words);
  d.set("rom_depth", std::to_string(rom.words.size()));
  d.set("rom_last", std::to_string(rom.words.size() - 1));
  d.set("rom_width", std::to_string(rom_width));
  d.set("rom_range", range_of(static_cast<int>(rom_width)));
  d.set("table_size", std::to_string(model.table.size()));
  std::string address, fields, field_text;
  for (size_t a = 0; a < n; ++a) address += (a ? ", " : "") + std::string("cell") + std::to_string(a);
  d.set("rom_address", n == 1 ? address : "{" + address + "}");
  d.set("rom_address_range", range_of(static_cast<int>(rom.address_bits)));
  list rom_fields_list;
  for (size_t f = 0; f < rom.field_names.size(); ++f) {
    fields += (f ? ", " : "") + rom.field_names[f];
    field_text += (f ? ", " : "") + rom.field_names[f] + " (" + std::to_string(rom.field_bits[f]) + ")";
    data fd;
    fd.set("name", rom.field_names[f]);
    fd.set("range", range_of(rom.field_bits[f]));
    rom_fields_list.push_back(fd);
  }
  d.set("rom_fields", rom_fields_list);
  d.set("rom_field_bus", "{" + fields + "}");
  d.set("rom_field_text", field_text);

  // The blends: sums, their widths and the cuts between them.
  const std::string t_last = "$signed({1'b0, t" + std::to_string(n - 1) + "})";
  const auto t_of = [&](size_t a) { return "$signed({1'b0, t" + std::to_string(a) + "})"; };
  d.set("t_last", t_last);
  d.set("t_first", t_of(0));
  if (n >= 2) d.set("t_middle", t_of(n - 2));
  d.set("sum_range", range_of(kSumBits));
  d.set("sum_round", lit_s(kSumBits, std::int64_t{1} << 32));
  size_t stage = 2;
  const auto field_bits = [&](size_t f) { return rom.field_bits[f]; };
  if (n == 1) {
    d.set("z0_shifted", shifted("z0", field_bits(0), 16, 32));
    d.set("cut_blend0", cut("blend0", stage, "omega_d, velocity_f", "omega, velocity_b",
                            {"wire signed [15:0] omega;", "wire signed [15:0] velocity_b;"}, 32));
  }
  if (n == 2) {
    const int e_bits = std::min(kSumBits, bounds.e.bits());
    d.set("e_range", range_of(e_bits));
    d.set("z00_shifted", shifted("z00", field_bits(0), 16, 32));
    d.set("d10_shifted", shifted("d10", field_bits(2), 16, e_bits));
    d.set("a_shifted", shifted("a", 32, 17, kSumBits));
    const std::string t0 = "t0", t0_range = range_of(plans[0].t_bits);
    d.set("cut_blend1", cut("blend1", stage, "a_d, e_d, t0, velocity_f", "a, e, t0_b, velocity_b",
                            {"wire signed [31:0] a;", "wire signed " + range_of(e_bits) + " e;",
                             "wire " + t0_range + " t0_b;", "wire signed [15:0] velocity_b;"},
                            32 + e_bits + plans[0].t_bits + 16));
    d.set("cut_blend0", cut("blend0", stage + 1, "omega_d, velocity_b", "omega, velocity_bb",
                            {"wire signed [15:0] omega;", "wire signed [15:0] velocity_bb;"}, 32));
  }
  if (n == 3) {
    const int a_bits = bounds.a.bits(), da_bits = bounds.da.bits(), x_bits = std::max(bounds.x.bits(), 17);
    const int b_bits = x_bits - 16, db_bits = std::min(kSumBits, std::max(bounds.db.bits(), b_bits + 1));
    d.set("a_range", range_of(a_bits));
    d.set("da_range", range_of(da_bits));
    d.set("x_range", range_of(x_bits));
    d.set("x_top", std::to_string(x_bits - 1));
    d.set("b_range", range_of(b_bits));
    d.set("db_range", range_of(db_bits));
    d.set("x_round", lit_s(x_bits, 32768));
    d.set("z000_shifted", shifted("z000", field_bits(0), 16, a_bits));
    d.set("d010_shifted", shifted("d010", field_bits(2), 16, da_bits));
    d.set("z100_shifted", shifted("z100", field_bits(4), 16, a_bits));
    d.set("d110_shifted", shifted("d110", field_bits(6), 16, da_bits));
    d.set("a00_shifted", shifted("a00", a_bits, 16, x_bits));
    d.set("a10_shifted", shifted("a10", a_bits, 16, x_bits));
    d.set("b0_shifted", shifted("b0", b_bits, 17, kSumBits));
    const std::string t0_range = range_of(plans[0].t_bits), t1_range = range_of(plans[1].t_bits);
    d.set("cut_blend2", cut("blend2", stage, "a00_d, da0_d, a10_d, da1_d, t1, t0, velocity_f",
                            "a00, da0, a10, da1, t1_b, t0_b, velocity_b",
                            {"wire signed " + range_of(a_bits) + " a00;", "wire signed " + range_of(da_bits) + " da0;",
                             "wire signed " + range_of(a_bits) + " a10;", "wire signed " + range_of(da_bits) + " da1;",
                             "wire " + t1_range + " t1_b;", "wire " + t0_range + " t0_b;", "wire signed [15:0] velocity_b;"},
                            2 * a_bits + 2 * da_bits + plans[1].t_bits + plans[0].t_bits + 16));
    d.set("cut_blend1", cut("blend1", stage + 1, "b0_d, db_d, t0_b, velocity_b", "b0, db, t0_bb, velocity_bb",
                            {"wire signed " + range_of(b_bits) + " b0;", "wire signed " + range_of(db_bits) + " db;",
                             "wire " + t0_range + " t0_bb;", "wire signed [15:0] velocity_bb;"},
                            b_bits + db_bits + plans[0].t_bits + 16));
    d.set("cut_blend0", cut("blend0", stage + 2, "omega_d, velocity_bb", "omega, velocity_bbb",
                            {"wire signed [15:0] omega;", "wire signed [15:0] velocity_bbb;"}, 32));
  }
  d.set("velocity_k", n == 1 ? "velocity_b" : n == 2 ? "velocity_bb" : "velocity_bbb");
  d.set("cut_products", cut("products", pipeline.stages.size() - 2, "omega, forward_d, turn_d", "omega_k, forward, turn",
                            {"wire signed [15:0] omega_k;", "wire signed [31:0] forward;", "wire signed [31:0] turn;"}, 80));
  d.set("cut_out", cut("out", pipeline.stages.size() - 1, "omega_k, wheel_left_d, wheel_right_d",
                       "omega_q, wheel_left_q, wheel_right_q", {}, 48));

  // Output, kinematics.
  d.set("output_name", model.output_name);
  d.set("output_format", model.output_format.name());
  d.set("output_unit", model.output_unit);
  d.set("output_min_code", std::to_string(model.output_min_code));
  d.set("output_max_code", std::to_string(model.output_max_code));
  d.set("wheel_format", k.wheel_format.name());
  d.set("wheel_limit_code", std::to_string(k.wheel_limit_code));
  const std::string velocity_k = n == 1 ? "velocity_b" : n == 2 ? "velocity_bb" : "velocity_bbb";
  d.set("forward_product", constant_product(velocity_k, 16, k.velocity_gain, 32));
  d.set("turn_product", constant_product("omega", 16, k.omega_gain, 32));
  d.set("velocity_gain_value", std::to_string(k.velocity_gain));
  d.set("omega_gain_value", std::to_string(k.omega_gain));
  d.set("gain_shift", std::to_string(k.gain_shift));
  d.set("gain_half", lit_s(32, std::int64_t{1} << (k.gain_shift - 1)));
  d.set("limit33", lit_s(33, k.wheel_limit_code));
  d.set("limit16", lit_s(16, k.wheel_limit_code));
  d.set("spec_robot", "R = " + format_number(spec.robot->wheel_radius_m) + " m, b = " + format_number(spec.robot->track_width_m) + " m");

  const std::string verilog = render_template("flc.v", d);
  std::vector<GeneratedFile> c_files = emit_c_sources(model, spec);
  std::vector<GeneratedFile> files = {{model.prefix + "_flc.v", verilog}};
  for (GeneratedFile& file : c_files)
    if (file.name == model.prefix + "_flc_model.hpp") files.push_back(std::move(file));
  return files;
}

}  // namespace flcgen
