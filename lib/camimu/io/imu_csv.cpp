// IMU CSV reader: parses, converts to SI, validates, then checks units and gaps (imu_csv.hpp).
#include "camimu/io/imu_csv.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <exception>
#include <future>
#include <system_error>
#include <thread>

#include <fmt/format.h>

#include "camimu/core/errors.hpp"
#include "camimu/core/log.hpp"
#include "camimu/core/units.hpp"
#include "camimu/io/imu_checks.hpp"
#include "camimu/io/parse_util.hpp"
#include "camimu/io/ros_csv.hpp"

namespace camimu {
namespace {
using namespace io_detail;

constexpr const char* kFieldNames[7] = {"timestamp", "w_x", "w_y", "w_z", "a_x", "a_y", "a_z"};

struct Layout {
  char delimiter = ',';
  int col[7] = {0, 1, 2, 3, 4, 5, 6};  // t, wx, wy, wz, ax, ay, az
  int col_t_nanosec = -1;              // >= 0: the stamp is sec (col[0]) + nanosec (ros2-csv)
  size_t min_fields = 7;
  bool exact_field_count = true;
  TimeUnit time_unit = TimeUnit::ns;
};

Layout layout_for(const ImuFormat& format, const std::string& path, std::string_view text) {
  Layout l;
  l.time_unit = format.time_unit;
  if (format.kind == ImuFormat::Kind::euroc) return l;
  l.delimiter = format.delimiter;
  l.exact_field_count = false;
  int cols[7] = {format.col_t,        format.col_gyro[0],  format.col_gyro[1], format.col_gyro[2],
                 format.col_accel[0], format.col_accel[1], format.col_accel[2]};
  if (format.kind == ImuFormat::Kind::rostopic_csv || format.kind == ImuFormat::Kind::ros2_csv) {
    const RosImuLayout r = ros_imu_layout_of(text, format.kind == ImuFormat::Kind::rostopic_csv, path);
    l.delimiter = ',';
    l.time_unit = TimeUnit::ns;
    l.col_t_nanosec = r.col_t_nanosec;
    cols[0] = r.col_t;
    for (int k = 0; k < 3; ++k) cols[1 + k] = r.col_gyro[k], cols[4 + k] = r.col_accel[k];
  }
  int max_col = 0;
  for (int i = 0; i < 7; ++i) {
    if (cols[i] < 0 || cols[i] >= static_cast<int>(kMaxFields))
      throw InputError(path, 0, kFieldNames[i],
                       "column index " + std::to_string(cols[i]) + " is outside 0.." + std::to_string(kMaxFields - 1));
    l.col[i] = cols[i];
    max_col = std::max(max_col, cols[i]);
  }
  if (l.col_t_nanosec >= 0) max_col = std::max(max_col, l.col_t_nanosec);
  l.min_fields = static_cast<size_t>(max_col) + 1;
  return l;
}

// Line numbers of samples without storing one per sample: data lines are consecutive except
// where blank/comment/header lines were skipped, and those are recorded by sample index.
struct LineMap {
  std::vector<size_t> skips;  // samples.size() at each skipped line
  size_t line_of(size_t sample_index) const {
    const auto n_before = std::upper_bound(skips.begin(), skips.end(), sample_index) - skips.begin();
    return sample_index + 1 + static_cast<size_t>(n_before);
  }
};

}  // namespace

namespace {

// The message for a line of the wrong width. A line of 4 fields (t x y z) under any delimiter is
// one sensor of an IMU split in two files (a phone's gyroscope.txt), which --gyro and --accel read.
std::string wrong_width_message(std::string_view line, const Layout& layout, size_t n, const Fields& f,
                                bool unterminated, size_t ln) {
  const std::string m =
      field_count_message(line, layout.delimiter, layout.min_fields, !layout.exact_field_count, n, "imu.delimiter");
  Fields g;
  const char d = detect_delimiter(line);
  if (layout.min_fields >= 7 && split_fields(line, d, g) == 4 && !unterminated)
    return m.substr(0, m.find(';')) + "; the line has 4 " + delimiter_name(d) +
           " fields (t x y z): this is one sensor of an IMU split in two files; pass --gyro FILE --accel FILE "
           "(imu.gyro.path, imu.accel.path)";
  return m + field_count_cause(f, layout.min_fields, n, unterminated, ln, "imu.columns, --imu-columns");
}

// Everything the per-line parse needs besides the text.
struct ParseContext {
  const Layout& layout;
  const ImuFormat& format;
  const std::string& path;
  double gyro_scale;
  double accel_scale;
};

// The state the line loop carries from one line to the next: whether the next non-comment line
// may still be a header, and the previous sample's stamp and line (for check_increasing).
struct LineState {
  bool header_possible = true;
  std::string_view header;  // the header line, when there was one
  int64_t prev_t_ns = 0;
  size_t prev_line = 0;
};

// Parses the lines of `text` (numbered from line_offset + 1), appending to `samples` and, for
// each blank/comment/header line, samples.size() to `skips`. Updates `state`. Returns the
// number of lines in `text`. A set `cancel` makes it stop early (result then unused).
size_t parse_lines(std::string_view text, size_t line_offset, const ParseContext& c, LineState& state,
                   std::vector<ImuSample>& samples, std::vector<size_t>& skips,
                   const std::atomic<bool>* cancel = nullptr) {
  const Layout& layout = c.layout;
  const std::string& path = c.path;
  LineCursor cursor(text);
  Fields f;
  std::string_view line;
  while (cursor.next(line)) {
    const size_t ln = line_offset + cursor.line_number();
    if (cancel && (ln & 0xFFFF) == 0 && cancel->load(std::memory_order_relaxed)) break;
    if (skip_non_data_line(line, ln, state.header_possible, state.header, path)) {
      skips.push_back(samples.size());
      continue;
    }
    const size_t n = split_fields(line, layout.delimiter, f);
    if (layout.exact_field_count ? n != layout.min_fields : n < layout.min_fields) {
      throw_line_error(path, ln, "",
                       wrong_width_message(line, layout, n, f, cursor.unterminated(), ln) +
                           export_format_hint(state.header, "imu.format"),
                       line);
    }
    ImuSample s;
    s.t_ns = layout.col_t_nanosec >= 0
                 ? parse_sec_nanosec_fields(f[layout.col[0]], f[layout.col_t_nanosec], path, ln, line)
                 : parse_time_field(f[layout.col[0]], layout.time_unit, path, ln, line);
    check_increasing(s.t_ns, ln, state.prev_t_ns, state.prev_line, path);
    for (int k = 0; k < 3; ++k)
      s.gyro_radps[k] = c.gyro_scale * parse_value_field(f[layout.col[1 + k]], kFieldNames[1 + k], path, ln, line);
    for (int k = 0; k < 3; ++k)
      s.accel_mps2[k] = c.accel_scale * parse_value_field(f[layout.col[4 + k]], kFieldNames[4 + k], path, ln, line);
    samples.push_back(s);
    state.prev_t_ns = s.t_ns;
    state.prev_line = ln;
  }
  return cursor.line_number();
}

constexpr std::string_view kBom = "\xEF\xBB\xBF";

// Where the text can be cut in two at a line start near the middle, or 0 when it cannot. The
// second part never starts with a UTF-8 BOM: LineCursor skips one only at the start of the
// whole text, so a cut there would change how that line is read.
size_t split_point(std::string_view text) {
  size_t from = text.size() / 2;
  for (;;) {
    const void* nl = from < text.size() ? std::memchr(text.data() + from, '\n', text.size() - from) : nullptr;
    if (!nl) return 0;
    const size_t cut = static_cast<size_t>(static_cast<const char*>(nl) - text.data()) + 1;
    if (cut >= text.size()) return 0;
    if (text.substr(cut, kBom.size()) != kBom) return cut;
    from = cut;
  }
}

// The line loop over the whole text in two halves on two threads; the result (samples, skipped
// lines, the first error) is the same as parse_lines over the whole text.
//
// The first half is parsed exactly as the sequential loop would. The second half is parsed
// speculatively on the other thread as if a data line had already been seen (no header) and
// without a previous stamp; its lines are numbered from 1 and only its sample values and skip
// positions are kept. The speculation matches the sequential parse unless (a) the first half held
// no non-comment line (a header may then be in the second half) or (b) the second half threw
// (its message would carry local line numbers, and an earlier stamp check might have fired
// first); in both cases the second half is parsed again on this thread with the true state
// and line offset. Otherwise the one check that spans the cut, the first stamp of the second half
// against the last of the first, is made here: it throws exactly what the sequential loop would.
void parse_lines_two_threads(std::string_view text, size_t cut, const ParseContext& c, std::vector<ImuSample>& samples,
                             std::vector<size_t>& skips) {
  const std::string_view first = text.substr(0, cut), second = text.substr(cut);
  std::vector<ImuSample> samples2;
  std::vector<size_t> skips2;
  std::exception_ptr error2;
  std::atomic<bool> cancel{false};
  // The second half's line count, counted once by the worker and used by both threads to reserve.
  std::promise<size_t> lines2_promise;
  std::future<size_t> lines2 = lines2_promise.get_future();
  auto parse_second = [&] {
    try {
      const size_t n2 = LineCursor(second).count_lines();
      lines2_promise.set_value(n2);
      samples2.reserve(n2);
      LineState speculative;
      speculative.header_possible = false;
      parse_lines(second, 0, c, speculative, samples2, skips2, &cancel);
    } catch (...) {
      error2 = std::current_exception();
    }
  };
  std::thread worker;
  try {
    worker = std::thread(log::carry(parse_second));
  } catch (const std::system_error&) {
    LineState state;
    samples.reserve(LineCursor(text).count_lines());
    parse_lines(text, 0, c, state, samples, skips);
    return;
  }
  LineState state;
  size_t n_lines1 = 0;
  try {
    const size_t n1 = LineCursor(first).count_lines();
    samples.reserve(n1 + lines2.get());
    n_lines1 = parse_lines(first, 0, c, state, samples, skips);
  } catch (...) {
    // The first half holds the earlier lines: its error is the one the sequential parse reports.
    cancel.store(true, std::memory_order_relaxed);
    worker.join();
    throw;
  }
  worker.join();
  if (state.header_possible || error2) {
    parse_lines(second, n_lines1, c, state, samples, skips);
    return;
  }
  if (!samples2.empty()) {
    // Line of the second half's first sample: its index plus the lines skipped before it.
    const size_t skipped_before =
        static_cast<size_t>(std::upper_bound(skips2.begin(), skips2.end(), 0) - skips2.begin());
    check_increasing(samples2.front().t_ns, n_lines1 + 1 + skipped_before, state.prev_t_ns, state.prev_line, c.path);
  }
  const size_t offset = samples.size();
  for (const size_t k : skips2) skips.push_back(offset + k);
  samples.insert(samples.end(), samples2.begin(), samples2.end());
}

}  // namespace

ImuSeries parse_imu_csv_text(std::string_view text, const std::string& path, const ImuFormat& format,
                             size_t parallel_min_bytes) {
  const Layout layout = layout_for(format, path, text);
  if (!(format.max_gap_periods > 1.0))
    throw InputError(path, 0, "max_gap_periods", "must be > 1, got " + fmt::format("{:g}", format.max_gap_periods));
  const double gyro_scale = format.gyro_unit == GyroUnit::degps ? kDegToRad : 1.0;
  const double accel_scale = format.accel_unit == AccelUnit::g ? format.standard_gravity_mps2 : 1.0;
  const ParseContext ctx{layout, format, path, gyro_scale, accel_scale};

  ImuSeries series;
  series.path = path;
  LineMap lines;
  const size_t cut = text.size() > parallel_min_bytes ? split_point(text) : 0;
  if (cut > 0) {
    parse_lines_two_threads(text, cut, ctx, series.samples, lines.skips);
  } else {
    series.samples.reserve(LineCursor(text).count_lines());
    LineState state;
    parse_lines(text, 0, ctx, state, series.samples, lines.skips);
  }
  if (series.samples.empty())
    throw InputError(path, 0, "", "no data lines (the file is empty or holds only a header and comments)");

  const int64_t median_step = median_step_ns_of(series.samples, [](const ImuSample& s) { return s.t_ns; });
  const std::string time_warning = time_unit_warning(layout.time_unit, median_step, series.samples.back().t_ns);
  if (!time_warning.empty()) add_imu_warning(series, time_warning);
  const SampleLine line_of = [&lines](size_t i) { return lines.line_of(i); };
  check_imu_series(series, line_of, format, median_step, time_warning.empty());
  series.streams.push_back(stream_stats("imu", path, series.samples, format.max_gap_periods));
  return series;
}

ImuSeries read_imu_csv(const std::string& path, const ImuFormat& format, size_t parallel_min_bytes) {
  const FileBuffer buf = read_whole_file(path);
  return parse_imu_csv_text(buf.view(), path, format, parallel_min_bytes);
}

}  // namespace camimu
