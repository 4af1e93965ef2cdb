// The main() of every benchmark program: Google Benchmark with a reporter
// that prints the usual console table and appends one JSON line per result
// to the results file. The conventions are described in bench_util.h.
#include "bench_util.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

namespace afm_bench {
namespace {

// afm benchmark name -> peer benchmark name. A function-local static because
// peer() runs from other files' static initialisers.
std::map<std::string, std::string> &peers() {
    static std::map<std::string, std::string> m;
    return m;
}

struct Result {
    std::string name, unit;
    double value;
    bool higher_is_better;
};

std::string json_string(const std::string &s) {
    std::string o = "\"";
    for (char c : s) {
        switch (c) {
        case '"': o += "\\\""; break;
        case '\\': o += "\\\\"; break;
        case '\n': o += "\\n"; break;
        case '\t': o += "\\t"; break;
        default:
            if (static_cast<unsigned char>(c) < 0x20) {
                char buf[8];
                std::snprintf(buf, sizeof buf, "\\u%04x", c);
                o += buf;
            } else {
                o += c;
            }
        }
    }
    return o + "\"";
}

// JSON has no NaN or infinity: a ratio of two zero counts (0 / 0) is null,
// which every JSON reader takes, where "-nan" breaks them all.
std::string json_number(double v) {
    if (!std::isfinite(v))
        return "null";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

std::string cpu_model() {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line)) {
        if (line.compare(0, 10, "model name") == 0) {
            size_t colon = line.find(':');
            if (colon != std::string::npos) {
                size_t b = line.find_first_not_of(" \t", colon + 1);
                return b == std::string::npos ? "" : line.substr(b);
            }
        }
    }
    return "unknown";
}

std::string iso_time_utc() {
    std::time_t t = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return buf;
}

std::string results_path() {
    if (const char *p = std::getenv("AFM_BENCH_OUT"); p != nullptr && *p != '\0')
        return p;
    const char *b = std::getenv("BUILD");
    return std::string(b != nullptr && *b != '\0' ? b : "build") + "/bench/results.jsonl";
}

// The name without the "/real_time" or "/manual_time" Google Benchmark adds,
// so that a pairing does not depend on how a benchmark is timed.
std::string result_name(const benchmark::BenchmarkReporter::Run &r) {
    const benchmark::BenchmarkName &n = r.run_name;
    std::string s = n.function_name;
    for (const std::string *part : {&n.args, &n.threads})
        if (!part->empty())
            s += "/" + *part;
    return s;
}

bool counter_higher_is_better(const std::string &key, const benchmark::Counter &c) {
    if (c.flags & benchmark::Counter::kInvert)
        return false;
    if (c.flags & benchmark::Counter::kIsRate)
        return true;
    if (key.compare(0, 2, "f1") == 0) // a learner's F1
        return true;
    return key.size() >= 2 && key.compare(key.size() - 2, 2, "/s") == 0;
}

class Reporter : public benchmark::ConsoleReporter {
  public:
    explicit Reporter(OutputOptions opts) : ConsoleReporter(opts) {}

    void ReportRuns(const std::vector<Run> &runs) override {
        ConsoleReporter::ReportRuns(runs);
        for (const Run &r : runs) {
            if (r.error_occurred)
                continue;
            // One value per benchmark: the run itself, or with repetitions
            // the median of them.
            if (r.run_type == Run::RT_Aggregate ? r.aggregate_name != "median" : r.repetitions > 1)
                continue;
            const std::string name = result_name(r);
            results_.push_back({name, benchmark::GetTimeUnitString(r.time_unit), r.GetAdjustedRealTime(), false});
            for (const auto &kv : r.counters)
                results_.push_back({name, kv.first, kv.second.value, counter_higher_is_better(kv.first, kv.second)});
        }
    }

    void Finalize() override {
        ConsoleReporter::Finalize();
        if (results_.empty())
            return;
        const std::string path = results_path();
        std::error_code ec;
        const std::filesystem::path parent = std::filesystem::path(path).parent_path();
        if (!parent.empty())
            std::filesystem::create_directories(parent, ec);
        std::ofstream out(path, std::ios::app);
        if (!out) {
            std::fprintf(stderr, "bench: cannot append to %s\n", path.c_str());
            ok_ = false;
            return;
        }
        const std::string tail = ", \"time\": " + json_string(iso_time_utc()) + ", \"host\": {\"nproc\": " +
                                 std::to_string(std::thread::hardware_concurrency()) +
                                 ", \"cpu\": " + json_string(cpu_model()) + "}}";
        for (const Result &res : results_) {
            out << "{\"name\": " << json_string(res.name) << ", \"value\": " << json_number(res.value)
                << ", \"unit\": " << json_string(res.unit);
            auto p = peers().find(res.name);
            if (p != peers().end()) {
                const Result *other = find(p->second, res.unit);
                if (other != nullptr) {
                    const double ratio = res.higher_is_better ? res.value / other->value : other->value / res.value;
                    out << ", \"peer\": " << json_string(other->name) << ", \"peer_value\": "
                        << json_number(other->value) << ", \"ratio\": " << json_number(ratio);
                }
            }
            out << tail << "\n";
        }
        if (!out) {
            std::fprintf(stderr, "bench: error writing %s\n", path.c_str());
            ok_ = false;
        }
    }

    bool ok() const { return ok_; }

  private:
    const Result *find(const std::string &name, const std::string &unit) const {
        for (const Result &r : results_)
            if (r.name == name && r.unit == unit)
                return &r;
        return nullptr;
    }

    std::vector<Result> results_;
    bool ok_ = true;
};

} // namespace

bool peer(const std::string &afm_name, const std::string &peer_name) {
    peers()[afm_name] = peer_name;
    return true;
}

void die(const char *fmt, ...) {
    std::fputs("bench: ", stderr);
    va_list ap;
    va_start(ap, fmt);
    std::vfprintf(stderr, fmt, ap);
    va_end(ap);
    std::fputc('\n', stderr);
    std::exit(2);
}

} // namespace afm_bench

int main(int argc, char **argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv))
        return 1;
    afm_bench::Reporter reporter(isatty(STDOUT_FILENO) ? benchmark::ConsoleReporter::OO_ColorTabular
                                                       : benchmark::ConsoleReporter::OO_Tabular);
    benchmark::RunSpecifiedBenchmarks(&reporter);
    benchmark::Shutdown();
    return reporter.ok() ? 0 : 1;
}
