// keyray compare: regression testing of frames against references.

#include "commands.hpp"

#include <keyray/cli/app.hpp>
#include <keyray/core/error.hpp>
#include <keyray/core/limits.hpp>
#include <keyray/core/paths.hpp>
#include <keyray/core/text.hpp>
#include <keyray/io/compare.hpp>
#include <keyray/io/image_file.hpp>
#include <keyray/io/sequence.hpp>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <regex>
#include <sstream>

namespace keyray::cli {
namespace {

namespace fs = std::filesystem;

struct CompareOptions {
    std::string test, reference, diff, report, metric = "numeric";
    io::Thresholds t;
};

/// One row of the comparison: a frame (or "-" for two single images) and its two files.
struct Pair {
    std::optional<int> frame;
    std::string test, reference;  // empty: missing on that side
};

std::vector<Pair> pairInputs(const std::string& test, const std::string& reference) {
    using io::isSequence;
    using io::listSequence;
    for (const std::string& spec : {test, reference})
        if (!isSequence(spec) && !fs::exists(spec)) throw Error(ErrorKind::MissingInput, spec + ": no such file");
    const bool a = isSequence(test), b = isSequence(reference);
    if (a != b) throw Error(ErrorKind::Usage, "compare an image with an image, or a sequence (a folder or a #### pattern) with a sequence");
    if (!a) return {Pair{std::nullopt, test, reference}};
    const auto testFrames = listSequence(test), referenceFrames = listSequence(reference);
    if (testFrames.empty() && referenceFrames.empty()) throw Error(ErrorKind::MissingInput, "no frames found in " + test + " or " + reference);
    std::map<int, Pair> pairs;
    for (const auto& [f, path] : testFrames) pairs[f].test = path;
    for (const auto& [f, path] : referenceFrames) pairs[f].reference = path;
    std::vector<Pair> out;
    for (auto& [f, pair] : pairs) {
        pair.frame = f;
        out.push_back(pair);
    }
    return out;
}

std::string base64(const std::string& bytes) {
    static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    std::size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        const unsigned v = (unsigned(uint8_t(bytes[i])) << 16) | (unsigned(uint8_t(bytes[i + 1])) << 8) | unsigned(uint8_t(bytes[i + 2]));
        for (int k = 3; k >= 0; --k) out += table[(v >> (6 * k)) & 63];
    }
    if (i < bytes.size()) {
        const unsigned v = (unsigned(uint8_t(bytes[i])) << 16) | (i + 1 < bytes.size() ? unsigned(uint8_t(bytes[i + 1])) << 8 : 0u);
        out += table[(v >> 18) & 63];
        out += table[(v >> 12) & 63];
        out += i + 1 < bytes.size() ? table[(v >> 6) & 63] : '=';
        out += '=';
    }
    return out;
}

/// A PNG of \p image as a data: URI, for the self-contained report.
std::string pngDataUri(const OIIO::ImageBuf& image, const fs::path& scratch) {
    const std::string file = (scratch / "report-image.png").string();
    io::writeImageAtomically(image, file, OIIO::TypeDesc::UINT8);
    std::ifstream in(file, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    fs::remove(file);
    return "data:image/png;base64," + base64(bytes.str());
}

std::string htmlEscape(const std::string& s) {
    std::string out;
    for (char c : s) out += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
    return out;
}

struct Row {
    Pair pair;
    io::ComparisonResult result;
    std::optional<OIIO::ImageBuf> test, reference;
};

std::string frameLabel(const Pair& p) { return p.frame ? std::to_string(*p.frame) : "-"; }

void writeReport(const std::string& path, std::vector<Row>& rows, const CompareOptions& o) {
    const fs::path scratch = fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
    io::createParentFolder(path);
    std::vector<Row*> order;
    order.reserve(rows.size());
    for (Row& r : rows) order.push_back(&r);
    std::stable_sort(order.begin(), order.end(), [](const Row* a, const Row* b) { return int(a->result.verdict) > int(b->result.verdict); });
    std::ostringstream html;
    html << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>keyray compare</title><style>"
            "body{font-family:sans-serif;background:#222;color:#ddd;margin:2em}table{border-collapse:collapse}"
            "td,th{padding:4px 10px;text-align:left}img{image-rendering:pixelated;max-width:32vw;border:1px solid #555}"
            ".FAIL{color:#f66}.WARN{color:#fc6}.PASS{color:#6c6}h2{margin-top:2em}</style></head><body>\n"
         << "<h1>keyray compare</h1><p>test <code>" << htmlEscape(o.test) << "</code> against reference <code>"
         << htmlEscape(o.reference) << "</code>; failing frames first.</p>\n";
    for (Row* r : order) {
        const io::ComparisonResult& c = r->result;
        html << "<h2 class=\"" << io::toString(c.verdict) << "\">frame " << frameLabel(r->pair) << ": " << io::toString(c.verdict) << "</h2>\n<p>";
        if (!c.problem.empty()) html << htmlEscape(c.problem) << "<br>";
        if (c.pixels)
            html << "mean " << c.meanError << ", RMS " << c.rmsError << ", PSNR " << std::setprecision(4) << c.psnr << " dB, max "
                 << c.maxError << " at (" << c.maxX << ", " << c.maxY << ", " << c.maxChannel << "), " << c.failing << (c.failing == 1 ? " pixel over " : " pixels over ")
                 << o.t.fail << std::setprecision(6) << (c.meanFlip >= 0 ? ", mean FLIP " + formatNumber(c.meanFlip) : "");
        html << "</p>\n<table><tr><th>test</th><th>reference</th><th>difference (scaled to its maximum)</th></tr><tr>";
        for (const auto* image : {&r->test, &r->reference})
            html << "<td>" << (*image ? "<img src=\"" + pngDataUri(io::displayVersion(**image), scratch) + "\">" : "missing") << "</td>";
        const bool sameSize = r->test && r->reference && r->test->spec().width == r->reference->spec().width &&
                              r->test->spec().height == r->reference->spec().height && r->test->nchannels() == r->reference->nchannels();
        html << "<td>" << (sameSize ? "<img src=\"" + pngDataUri(io::differenceImage(*r->test, *r->reference), scratch) + "\">" : "") << "</td>";
        html << "</tr></table>\n";
    }
    html << "</body></html>\n";
    const std::string temporary = path + ".tmp";
    std::ofstream(temporary) << html.str();
    fs::rename(temporary, path);
}

}  // namespace

Command addCompare(CLI::App& app) {
    auto o = std::make_shared<CompareOptions>();
    CLI::App* command = app.add_subcommand("compare", "Compare images or frame sequences against references");
    command->add_option("test", o->test, "Test image, folder, or pattern (frame_####.png)")->required();
    command->add_option("reference", o->reference, "Reference image, folder, or pattern")->required();
    command->add_option("--fail", o->t.fail, "A pixel fails when a channel differs by more than this")->capture_default_str();
    command->add_option("--failpercent", o->t.failPercent, "Percentage of pixels allowed to fail")->capture_default_str();
    command->add_option("--hardfail", o->t.hardFail, "Any one pixel differing by more than this fails the image")->capture_default_str();
    command->add_option("--failrelative", o->t.failRelative, "And by more than this fraction of the two values' mean");
    command->add_option("--warn", o->t.warn, "A pixel warns when a channel differs by more than this (default: --fail)");
    command->add_option("--warnpercent", o->t.warnPercent, "Percentage of pixels allowed to warn (default: --failpercent, or 0 with --warn)");
    command->add_option("--hardwarn", o->t.hardWarn, "Any one pixel over this warns");
    command->add_option("--warnrelative", o->t.warnRelative, "Relative warning threshold");
    command->add_option("--metric", o->metric, "numeric, or flip (numeric thresholds and mean FLIP <= --flipfail)")
        ->check(CLI::IsMember({"numeric", "flip"}))
        ->capture_default_str();
    command->add_option("--flipfail", o->t.flipFail, "With --metric flip: the largest mean FLIP that passes")->capture_default_str();
    command->add_option("--diff", o->diff, "Write a difference image per failing frame into this folder");
    command->add_option("--report", o->report, "Write one self-contained HTML page: test, reference and difference per frame");
    return {command, [o](std::ostream& out, std::ostream&) {
                for (double v : {o->t.fail, o->t.failPercent, o->t.failRelative, o->t.flipFail})
                    if (!(v >= 0)) throw Error(ErrorKind::Usage, "thresholds must be >= 0");
                std::vector<Row> rows;
                for (const Pair& pair : pairInputs(o->test, o->reference)) {
                    Row row{pair, {}, std::nullopt, std::nullopt};
                    io::ComparisonResult& r = row.result;
                    if (pair.test.empty() || pair.reference.empty()) {
                        r.verdict = io::Verdict::Fail;
                        r.problem = pair.test.empty() ? "missing in the test sequence" : "missing in the reference sequence";
                    }
                    auto read = [&](const std::string& path, std::optional<OIIO::ImageBuf>& image) {
                        if (path.empty()) return;
                        checkRead(path);  // --confine
                        if (io::isTruncatedPng(path)) {
                            r.verdict = io::Verdict::Fail;
                            r.problem = path + ": cannot read: it is truncated (a PNG without its IEND end chunk)";
                            return;
                        }
                        // The size the header claims, before any pixel is allocated (a PNG claiming
                        // 100000x100000 asked for 120 GB)
                        if (auto input = OIIO::ImageInput::open(path)) {
                            const OIIO::ImageSpec& spec = input->spec();
                            // The largest image side compare reads: the largest frame keyray renders
                            const int largest = resourceLimits().maxResolution;
                            if (spec.width > largest || spec.height > largest || spec.depth > 1) {
                                r.verdict = io::Verdict::Fail;
                                r.problem = path + ": " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                                            " is larger than keyray compares (" + std::to_string(largest) + " pixels a side, --max-resolution)";
                                return;
                            }
                        }
                        OIIO::ImageBuf buffer(path);
                        if (!buffer.read(0, 0, true, OIIO::TypeDesc::FLOAT)) {
                            r.verdict = io::Verdict::Fail;
                            r.problem = path + ": cannot read: " + buffer.geterror();
                            return;
                        }
                        image = std::move(buffer);
                    };
                    read(pair.test, row.test);
                    read(pair.reference, row.reference);
                    if (row.test && row.reference) r = io::compareImages(*row.test, *row.reference, o->t, o->metric == "flip");
                    rows.push_back(std::move(row));
                }

                // The table
                out << std::left << std::setw(7) << "frame" << std::right << std::setw(11) << "mean" << std::setw(11) << "rms"
                    << std::setw(8) << "psnr" << std::setw(11) << "max" << "  " << std::left << std::setw(18) << "at"
                    << std::right << std::setw(18) << "over fail" << (o->metric == "flip" ? "      flip" : "") << "  verdict\n";
                std::size_t counts[3] = {0, 0, 0};
                for (const Row& row : rows) {
                    const io::ComparisonResult& c = row.result;
                    ++counts[int(c.verdict)];
                    out << std::left << std::setw(7) << frameLabel(row.pair) << std::right;
                    if (c.pixels) {
                        std::ostringstream at, over;
                        at << "(" << c.maxX << ", " << c.maxY << ", " << c.maxChannel << ")";
                        over << c.failing << " (" << std::fixed << std::setprecision(3) << c.failingPercent() << "%)";
                        out << std::scientific << std::setprecision(3) << std::setw(11) << c.meanError << std::setw(11) << c.rmsError
                            << std::fixed << std::setprecision(1) << std::setw(8) << c.psnr << std::scientific << std::setprecision(3)
                            << std::setw(11) << c.maxError << "  " << std::left << std::setw(18) << (c.maxError > 0 ? at.str() : "-")
                            << std::right << std::setw(18) << over.str() << std::defaultfloat;
                        if (o->metric == "flip") out << std::fixed << std::setprecision(6) << std::setw(10) << c.meanFlip << std::defaultfloat;
                        out << "  " << io::toString(c.verdict);
                    } else {
                        out << "  " << io::toString(c.verdict);
                    }
                    if (!c.problem.empty()) out << ": " << c.problem;
                    out << "\n";
                }
                const bool frames = !rows.empty() && rows.front().pair.frame.has_value();
                out << "compare: " << rows.size() << (frames ? (rows.size() == 1 ? " frame" : " frames") : " image") << ": " << counts[0] << " pass, "
                    << counts[1] << " warn, " << counts[2] << " fail (fail " << formatNumber(o->t.fail) << ", failpercent "
                    << formatNumber(o->t.failPercent) << " %, hardfail " << formatNumber(o->t.hardFail)
                    << (o->metric == "flip" ? ", flipfail " + formatNumber(o->t.flipFail) : "") << ")\n";

                if (!o->diff.empty()) {
                    // Difference images are numbered like the test sequence (diff_0007.png for frame_####.png)
                    const int padding = io::isSequence(o->test) ? io::sequencePadding(o->test) : 1;
                    const std::string diffPattern = (fs::path(o->diff) / ("diff_" + std::string(std::size_t(padding), '#') + ".png")).string();
                    for (const Row& row : rows)
                        if (row.result.verdict == io::Verdict::Fail && row.test && row.reference && row.result.pixels)
                            io::writeImageAtomically(io::differenceImage(*row.test, *row.reference),
                                                     row.pair.frame ? io::framePath(diffPattern, *row.pair.frame) : (fs::path(o->diff) / "diff_image.png").string(),
                                                     OIIO::TypeDesc::UINT8);
                }
                if (!o->report.empty()) writeReport(o->report, rows, *o);
                return counts[2] ? int(kExitFailure) : int(kExitOk);
            }};
}

}  // namespace keyray::cli
