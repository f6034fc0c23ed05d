#include "cli/lab_contacts.hpp"

#include <sstream>

#include "cli/lab_report.hpp"
#include "cli/run_output.hpp"

namespace server {
namespace {

constexpr sim::ContactCause kCauses[] = {sim::ContactCause::obstacle, sim::ContactCause::command,
                                         sim::ContactCause::orientation_attraction,
                                         sim::ContactCause::repulsion, sim::ContactCause::none};

std::string share(std::uint64_t part, std::uint64_t whole) {
    return whole ? fmt(100.0 * static_cast<double>(part) / static_cast<double>(whole), 0) + " %"
                 : "-";
}

}  // namespace

ContactTally::ContactTally(std::vector<Place> places, std::string elsewhere)
    : places_(std::move(places)) {
    places_.push_back({std::move(elsewhere), {}});
    counts_.resize(places_.size());
}

std::size_t ContactTally::place_of(const sim::Vec2& p) const {
    for (std::size_t k = 0; k + 1 < places_.size(); ++k) {
        if (places_[k].box.contains(p))
            return k;
    }
    return places_.size() - 1;
}

void ContactTally::add(const sim::ManoeuvreRun& run, const std::string& condition) {
    const double dt =
        run.report.ticks ? run.report.sim_time / static_cast<double>(run.report.ticks) : 0.0;
    std::ostringstream csv;
    for (const sim::ContactRecord& c : run.report.contact_records) {
        const std::size_t place = place_of(c.where);
        ++counts_[place][static_cast<std::size_t>(c.cause)];
        ++total_;
        csv << condition << "," << run.seed << "," << c.tick << ","
            << fmt(static_cast<double>(c.tick) * dt, 3) << "," << c.robots.a << "," << c.robots.b
            << "," << fmt(c.where.x(), 3) << "," << fmt(c.where.y(), 3) << ","
            << places_[place].name << "," << sim::rule_name(c.rule_a) << ","
            << sim::rule_name(c.rule_b) << "," << c.commanded_a << "," << c.commanded_b << ","
            << fmt(c.zone_scale, 3) << "," << sim::contact_cause_name(c.cause) << "\n";
    }
    csv_ += csv.str();
}

std::uint64_t ContactTally::of(sim::ContactCause cause) const {
    std::uint64_t n = 0;
    for (const auto& place : counts_)
        n += place[static_cast<std::size_t>(cause)];
    return n;
}

std::string ContactTally::by_cause_per_run(int runs) const {
    std::string cell;
    for (sim::ContactCause cause : kCauses) {
        cell += (cell.empty() ? "" : ", ") + std::string(sim::contact_cause_name(cause)) + " " +
                fmt(static_cast<double>(of(cause)) / runs, 1);
    }
    return cell;
}

std::vector<std::string> ContactTally::place_header() {
    std::vector<std::string> header = {"place", "contacts", "share"};
    for (sim::ContactCause cause : kCauses)
        header.push_back(sim::contact_cause_name(cause));
    return header;
}

std::vector<std::vector<std::string>> ContactTally::place_rows() const {
    std::vector<std::vector<std::string>> rows;
    for (std::size_t k = 0; k < places_.size(); ++k) {
        std::uint64_t here = 0;
        for (std::uint64_t n : counts_[k])
            here += n;
        std::vector<std::string> row = {places_[k].name, std::to_string(here), share(here, total_)};
        for (sim::ContactCause cause : kCauses)
            row.push_back(share(counts_[k][static_cast<std::size_t>(cause)], here));
        rows.push_back(row);
    }
    return rows;
}

void ContactTally::write_csv(const std::filesystem::path& path) const {
    write_text_file(path,
                    "condition,seed,tick,t_s,robot_a,robot_b,x,y,place,rule_a,rule_b,commanded_a,"
                    "commanded_b,zone_scale,cause\n" +
                        csv_);
}

std::string minimum_distance_finding(const ContactTally& tally, int runs, const std::string& what) {
    std::ostringstream p;
    p << "<p><b>\"Each robot maintains a minimum distance to others at all times\"</b> (the "
         "paper, section II) ";
    if (tally.total() == 0) {
        p << "holds in " << what << ": no two robots touched in " << runs << " runs.</p>";
        return p.str();
    }
    const auto pct = [&](sim::ContactCause c) { return share(tally.of(c), tally.total()); };
    p << "does not hold in " << what << ": " << tally.total() << " robot contacts began in " << runs
      << " runs (" << fmt(static_cast<double>(tally.total()) / runs, 1)
      << " a run; two robots touch when their discs come within 1 mm, far inside the zone of "
         "repulsion). Causes: "
      << pct(sim::ContactCause::obstacle)
      << " while a robot avoided a wall (avoidance outranks repulsion in eq. 4), "
      << pct(sim::ContactCause::command)
      << " on a tick when the operator's angle command turned one of the two (eq. 10), "
      << pct(sim::ContactCause::repulsion)
      << " while both were repelling but could turn no faster than the turning-rate limit "
         "(eq. 5) at unchanged speed, "
      << pct(sim::ContactCause::orientation_attraction)
      << " with one robot aligning or attracted (no neighbour in its zone of repulsion), "
      << pct(sim::ContactCause::none)
      << " with neither perceiving anyone. Repulsion only chooses a direction: nothing in eq. "
         "1-5 slows a robot down, so a crowd squeezed by walls or turned by a command closes in "
         "faster than it can turn apart.</p>";
    return p.str();
}

}  // namespace server
