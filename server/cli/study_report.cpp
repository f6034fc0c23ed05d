#include "cli/study_report.hpp"

#include <algorithm>
#include <functional>
#include <set>

#include "cli/lab_report.hpp"
#include "cli/svg_plot.hpp"
#include "review/output_file.hpp"
#include "study/condition_summary.hpp"

namespace server {
namespace {

struct Figure {
    const char* title;
    const char* unit;
    std::function<const Interval&(const ConditionSummary&)> of;
};

// One dot a condition at its mean, a whisker over its 95 % interval, n under it.
std::string interval_plot(const Figure& figure, const std::vector<ConditionSummary>& rows) {
    double high = 0;
    for (const auto& r : rows)
        high = std::max(high, figure.of(r).high);
    Svg svg(520, 300);
    const PlotArea f{
        -0.5, static_cast<double>(rows.size()) - 0.5, 0, high > 0 ? high * 1.1 : 1, 70, 30, 430,
        220};
    std::vector<std::string> names;
    for (const auto& r : rows)
        names.push_back(r.condition);
    svg.text(f.left + f.width / 2, 18, figure.title, 14);
    svg.category_axes(f, names, figure.unit);
    for (std::size_t k = 0; k < rows.size(); ++k) {
        const Interval& i = figure.of(rows[k]);
        if (i.n == 0)
            continue;
        const double x = f.px(static_cast<double>(k));
        svg.line(x, f.py(i.low), x, f.py(i.high), palette(0), 2);
        svg.line(x - 6, f.py(i.low), x + 6, f.py(i.low), palette(0), 2);
        svg.line(x - 6, f.py(i.high), x + 6, f.py(i.high), palette(0), 2);
        svg.rect(x - 4, f.py(i.mean) - 4, 8, 8, palette(1));
        svg.text(x, f.top + f.height + 30, "n = " + std::to_string(i.n), 10);
    }
    return svg.str();
}

// The protocol's texts are the experimenter's, but a page shows them as text all the same.
std::string escaped(const std::string& text) {
    std::string out;
    for (const char c : text) {
        switch (c) {
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '&':
                out += "&amp;";
                break;
            case '"':
                out += "&quot;";
                break;
            default:
                out += c;
        }
    }
    return out;
}

std::string cell(const Interval& i, int digits) {
    if (i.n == 0)
        return "–";
    return fmt(i.mean, digits) + " [" + fmt(i.low, digits) + ", " + fmt(i.high, digits) + "]";
}

}  // namespace

std::filesystem::path write_study_report(const std::filesystem::path& dir,
                                         const db::StudyRecord& study,
                                         const StudyProtocol& protocol,
                                         const std::vector<TrialData>& data) {
    const auto rows = summarise(protocol, data);
    std::set<std::string> people;
    int done = 0, aborted = 0;
    for (const auto& d : data) {
        people.insert(d.participant.pid);
        done += d.trial.state == "done";
        aborted += d.trial.state == "aborted";
    }
    std::vector<std::vector<std::string>> table;
    for (const auto& r : rows)
        table.push_back({r.condition, cell(r.success, 2), cell(r.completion_time, 1),
                         cell(r.contacts, 1), cell(r.tlx, 1)});
    const std::vector<Figure> figures = {
        {"Success", "share of trials",
         [](const ConditionSummary& r) -> const Interval& { return r.success; }},
        {"Completion time (successful trials)", "s",
         [](const ConditionSummary& r) -> const Interval& { return r.completion_time; }},
        {"Contacts (robot-robot and robot-wall)", "contacts a trial",
         [](const ConditionSummary& r) -> const Interval& { return r.contacts; }},
        {"Workload (raw NASA-TLX)", "0-100",
         [](const ConditionSummary& r) -> const Interval& { return r.tlx; }}};
    std::string html =
        "<!doctype html><html><head><meta charset=\"utf-8\"><title>" + escaped(protocol.title) +
        "</title><style>body{font-family:sans-serif;max-width:1000px;margin:2em auto}"
        "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:4px 8px}"
        "</style></head><body><h1>" +
        escaped(protocol.title) + "</h1><p>Study " + std::to_string(study.id) + " (" + study.name +
        "), protocol " + study.protocol_hash + ": " + std::to_string(people.size()) +
        " participant(s), " + std::to_string(done) + " trial(s) done, " + std::to_string(aborted) +
        " aborted (kept in the export, left out here).</p>"
        "<p>Per condition, over the trials that ended by their end rule, training left out: the "
        "mean and its 95 % confidence interval (Student's t; for success, Wilson's score "
        "interval). Completion time is over the successful trials only.</p>" +
        html_table({"condition", "success", "completion time (s)", "contacts", "raw TLX"}, table);
    for (const auto& figure : figures)
        html += "<figure>" + interval_plot(figure, rows) + "</figure>";
    html += "<p>Data: the export (<code>swarmpilot study export " + std::to_string(study.id) +
            "</code>) holds every trial and answer, with a codebook.</p></body></html>\n";
    std::filesystem::create_directories(dir);
    const auto path = dir / "index.html";
    write_text_file(path, html);
    return path;
}

}  // namespace server
