#include "proto_vectors.hpp"

#include <nlohmann/json.hpp>

#include "proto/frame.hpp"
#include "proto/messages.hpp"
#include "proto/view_frame.hpp"

namespace testing_support {
namespace {

using nlohmann::json;

// Client messages as a client writes them, and what the server makes of each.
const char* const kMessages[][2] = {
    {"hello observer", R"({"type":"hello","role":"observer","name":"Ana"})"},
    {"hello operator", R"({"type":"hello","role":"operator","token":"s3cret","mission":1})"},
    {"hello replay", R"({"type":"hello","replay":7})"},
    {"command", R"({"type":"command","seq":12,"d_speed":0.02,"d_zones":-0.05,"d_angle_deg":-3})"},
    {"command angle only", R"({"type":"command","seq":13,"d_angle_deg":10.5})"},
    {"take_control", R"({"type":"take_control"})"},
    {"release_control", R"({"type":"release_control"})"},
    {"set_links", R"({"type":"set_links","robots":[3,7],"up":false})"},
    {"set_link_conditions",
     R"({"type":"set_link_conditions","loss":{"model":"gilbert_elliott","loss_good":0,"loss_bad":1,"good_to_bad":0.25,"bad_to_good":0.1},"uplink":{"latency_ms":200,"jitter_ms":0},"downlink":{"latency_ms":300.5,"jitter_ms":20}})"},
    {"set_link_conditions loss only",
     R"({"type":"set_link_conditions","loss":{"model":"bernoulli","p":0.4}})"},
    {"set_link_conditions nothing", R"({"type":"set_link_conditions"})"},
    {"set_link_conditions bad model", R"({"type":"set_link_conditions","loss":{"model":"lossy"}})"},
    {"go_to", R"({"type":"go_to","target":[31.5,-2]})"},
    {"go_to arrived", R"({"type":"go_to","target":null,"reason":"arrived"})"},
    {"go_to bad target", R"({"type":"go_to","target":[1]})"},
    {"mission pause", R"({"type":"mission","action":"pause"})"},
    {"mission reset", R"({"type":"mission","action":"reset"})"},
    {"replay seek", R"({"type":"replay","action":"seek","tick":900})"},
    {"replay speed", R"({"type":"replay","action":"speed","speed":0.25})"},
    {"replay step back", R"({"type":"replay","action":"step","ticks":-1})"},
    {"replay step zero", R"({"type":"replay","action":"step","ticks":0})"},
    {"ping", R"({"type":"ping","t":1234.5})"},
    {"focus", R"({"type":"focus","robot":4})"},
    {"focus off", R"({"type":"focus","robot":null})"},
    {"view", R"({"type":"view","rect":[10,20.5,30,40],"pixels":[1440,900]})"},
    {"view off", R"({"type":"view","rect":null})"},
    {"view empty rect", R"({"type":"view","rect":[30,20,10,40],"pixels":[1440,900]})"},
    {"view few pixels", R"({"type":"view","rect":[0,0,1,1],"pixels":[8,900]})"},
    {"invalid json", R"({"type":"command",)"},
    {"not an object", R"([1,2,3])"},
    {"no type", R"({"seq":1})"},
    {"unknown type", R"({"type":"teleport"})"},
    {"angle out of range", R"({"type":"command","seq":5,"d_angle_deg":50})"},
    {"number overflow", R"({"type":"command","seq":6,"d_speed":1e999})"},
    {"extra field", R"({"type":"ping","t":1,"x":2})"},
    {"operator without token", R"({"type":"hello","role":"operator"})"},
    {"deep nesting", R"({"type":"ping","t":[[[[[[[[[1]]]]]]]]]})"},
};

json describe(const proto::ParseResult& result) {
    if (const auto* e = std::get_if<proto::ParseError>(&result)) {
        json error = {{"code", proto::error_code_name(e->code)}, {"message", e->message}};
        if (e->ref_seq)
            error["ref_seq"] = *e->ref_seq;
        return {{"error", error}};
    }
    return {{"canonical", proto::encode_client_message(std::get<proto::ClientMessage>(result))}};
}

proto::StateFrame sample_frame(std::size_t robots) {
    proto::StateFrame f;
    f.kind = robots == 1 ? proto::FrameKind::replay : proto::FrameKind::live;
    f.flags = robots == 1 ? 1 : 0;
    f.tick = 1000 + robots;
    f.time = static_cast<double>(f.tick) / 30.0;
    f.bounds[0] = 0;
    f.bounds[1] = 0;
    f.bounds[2] = 40;
    f.bounds[3] = 60;
    f.mu_max = 1;
    f.summary = {20.5f, 10.25f, 1.5f, 0.75f, 0.125f, 0.5f, 1.5f, 0.875f};
    f.sent_at = 1797206400.25 + static_cast<double>(robots);
    for (std::size_t i = 0; i < robots; ++i) {
        const auto k = static_cast<std::uint32_t>(i);
        f.robots.push_back({static_cast<std::uint16_t>(k * 6553),
                            static_cast<std::uint16_t>(65535 - k * 1000),
                            static_cast<std::uint16_t>(k * 7000), static_cast<std::uint8_t>(k * 25),
                            static_cast<std::uint8_t>(k % 8)});
    }
    return f;
}

json frame_json(const proto::StateFrame& f) {
    json robots = json::array();
    for (std::size_t i = 0; i < f.robots.size(); ++i) {
        const auto& r = f.robots[i];
        robots.push_back({{"qx", r.x},
                          {"qy", r.y},
                          {"qheading", r.heading},
                          {"qmu", r.mu},
                          {"flags", r.flags},
                          {"x", f.x(i)},
                          {"y", f.y(i)},
                          {"heading", f.heading(i)},
                          {"mu", f.mu(i)}});
    }
    const auto& s = f.summary;
    return {{"kind", static_cast<int>(f.kind)},
            {"flags", f.flags},
            {"tick", f.tick},
            {"time", f.time},
            {"sent_at", f.sent_at},
            {"bounds", {f.bounds[0], f.bounds[1], f.bounds[2], f.bounds[3]}},
            {"mu_max", f.mu_max},
            {"summary",
             {{"centroid_x", s.centroid_x},
              {"centroid_y", s.centroid_y},
              {"mean_heading", s.mean_heading},
              {"mean_mu", s.mean_mu},
              {"min_mu", s.min_mu},
              {"mean_speed", s.mean_speed},
              {"mean_zone_scale", s.mean_zone_scale},
              {"polarization", s.polarization}}},
            {"robots", robots}};
}

// A view frame's meaning: frame_json of its records, their indices, and the view section.
json view_frame_json(const proto::StateFrame& f) {
    json out = frame_json(f);
    const proto::ViewSection& v = *f.view;
    out["view"] = {{"rect", {v.rect[0], v.rect[1], v.rect[2], v.rect[3]}},
                   {"swarm_count", v.swarm_count},
                   {"robot_index", v.robot_index},
                   {"cols", v.cols},
                   {"rows", v.rows},
                   {"density", v.density}};
    return out;
}

}  // namespace

std::map<std::string, std::string> proto_vectors() {
    std::map<std::string, std::string> files;
    json messages = json::array();
    for (const auto& m : kMessages) {
        json entry = {{"name", m[0]}, {"text", m[1]}};
        entry.update(describe(proto::parse_client_message(m[1])));
        messages.push_back(entry);
    }
    files["messages.json"] = messages.dump(2) + "\n";
    for (std::size_t n : {0, 1, 10}) {
        const auto frame = sample_frame(n);
        files["frame_" + std::to_string(n) + ".bin"] = proto::encode_frame(frame);
        files["frame_" + std::to_string(n) + ".json"] = frame_json(frame).dump(2) + "\n";
    }
    // The 10-robot frame seen through a view over its left half, on a 64 x 48 pixel canvas (an
    // 8 x 6 density grid over the 40 x 60 m world).
    const auto view = proto::view_of(sample_frame(10), {0, 0, 20, 60, 64, 48});
    files["frame_view.bin"] = proto::encode_frame(view);
    files["frame_view.json"] = view_frame_json(view).dump(2) + "\n";
    return files;
}

}  // namespace testing_support
