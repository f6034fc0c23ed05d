#include "study/study_protocol.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sim/json_fields.hpp"
#include "sim/simulation.hpp"

namespace server {

namespace {

using nlohmann::json;
using sim::JsonFieldError;
using sim::JsonFields;

constexpr std::size_t kMaxText = 20000;  // bytes of consent or instructions
const std::vector<std::string> kBuiltInQuestionnaires = {"nasa_tlx", "sus"};

bool is_name(const std::string& s) {
    return !s.empty() && s.size() <= 64 && std::all_of(s.begin(), s.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    });
}

std::string name_at(JsonFields& f, const std::string& key) {
    const auto s = f.string(key, 64);
    if (!is_name(s))
        f.fail(key, "must be 1-64 of a-z, 0-9, '_' and '-'");
    return s;
}

bool boolean_or(JsonFields& f, const std::string& key, bool fallback) {
    if (!f.has(key))
        return fallback;
    const auto& v = f.get(key);
    if (!v.is_boolean())
        f.fail(key, "must be true or false");
    return v.get<bool>();
}

std::string sim_seconds(double s) {
    char out[32];
    std::snprintf(out, sizeof out, "%g", s);
    return out;
}

std::string fnv1a_hex(const std::string& text) {
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (const unsigned char c : text)
        h = (h ^ c) * 0x100000001b3ULL;
    char out[17];
    std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h));
    return out;
}

// An optional object `key` of `parent`: `value` as given when absent, else with what `read`
// takes from the object (which must hold nothing else).
template <class T, class Read>
T optional_object(JsonFields& parent, const std::string& key, T value, Read read) {
    if (!parent.has(key))
        return value;
    auto f = parent.object(key);
    read(f, value);
    f.finish();
    return value;
}

ConsoleOptions console_of(JsonFields& parent, ConsoleOptions fallback) {
    return optional_object(parent, "console", fallback, [](JsonFields& f, ConsoleOptions& v) {
        v.ghost = boolean_or(f, "ghost", v.ghost);
    });
}

TrialEnd end_of(JsonFields& parent, TrialEnd fallback) {
    return optional_object(parent, "end", fallback, [](JsonFields& f, TrialEnd& v) {
        v.goal = boolean_or(f, "goal", v.goal);
        v.time_limit_s = f.number_or("time_limit_s", v.time_limit_s, 1, 24 * 3600);
    });
}

constexpr std::size_t kMaxProbes = 10;

std::vector<SituationProbe> probes_of(JsonFields& parent, std::vector<SituationProbe> fallback) {
    if (!parent.has("probes"))
        return fallback;
    const auto& list = parent.array("probes");
    if (list.size() > kMaxProbes)
        parent.fail("probes", "must hold at most " + std::to_string(kMaxProbes) + " probes");
    std::vector<SituationProbe> out;
    for (std::size_t k = 0; k < list.size(); ++k) {
        JsonFields f(list[k], parent.path_of("probes") + "[" + std::to_string(k) + "]");
        SituationProbe probe;
        probe.at_s = f.number("at_s", 0.1, 24 * 3600);
        if (!out.empty() && probe.at_s <= out.back().at_s)
            f.fail("at_s", "must be later than the probe before");
        probe.cut_off = probe.centre = false;
        for (const auto& asked : f.array("ask")) {
            const std::string what = asked.is_string() ? asked.get<std::string>() : "";
            bool& flag = what == "cut_off" ? probe.cut_off : probe.centre;
            if ((what != "cut_off" && what != "centre") || flag)
                f.fail("ask", "must list \"cut_off\" and/or \"centre\", each once");
            flag = true;
        }
        if (!probe.cut_off && !probe.centre)
            f.fail("ask", "must list \"cut_off\" and/or \"centre\"");
        f.finish();
        out.push_back(probe);
    }
    return out;
}

// The shipped scenario with the condition's seed, robot count and link model, read by the
// scenario reader itself so that its every rule holds.
sim::Scenario resolve(JsonFields& c, const std::string& scenario, std::uint64_t seed) {
    sim::Scenario base;
    try {
        base = sim::load_shipped_scenario(scenario);
    } catch (const std::exception& e) {
        c.fail("scenario", std::string("is not a shipped scenario (") + e.what() + ")");
    }
    json doc = json::parse(base.source_json);
    doc["sim"]["seed"] = seed;
    if (c.has("robots"))
        doc["swarm"]["count"] = c.integer("robots", 1);
    if (c.has("link"))
        doc["control"]["link"] = c.get("link");
    static const std::string kSource = "scenario";
    try {
        return sim::parse_scenario(doc.dump(), kSource);
    } catch (const sim::ScenarioError& e) {
        // The scenario reader names the scenario's key: blame the override that set it.
        const std::string problem = std::string(e.what()).substr(kSource.size() + 2);
        const std::string key = problem.starts_with("control.link")  ? "link"
                                : problem.starts_with("swarm.count") ? "robots"
                                                                     : "scenario";
        throw JsonFieldError{c.path_of(key), "makes the scenario invalid: " + problem};
    }
}

// The scenario with `k` links down from the start, chosen from its seed as `swarmpilot run
// --fail-links` chooses them, written into its JSON (control.failed_links) so that the trial's
// recorded scenario says which.
sim::Scenario with_failed_links(const sim::Scenario& scenario, int k) {
    sim::Scenario chosen = scenario;
    sim::fail_links_from_seed(chosen, k);
    json doc = json::parse(scenario.source_json);
    doc["control"]["failed_links"] = chosen.control.failed_links;
    return sim::parse_scenario(doc.dump(), "scenario");
}

StudyCondition condition_of(JsonFields& all, const std::string& name, const TrialEnd& end,
                            const std::vector<SituationProbe>& probes) {
    auto c = all.object(name);
    StudyCondition out;
    out.name = name;
    out.scenario = c.string("scenario", 64);
    out.seed = static_cast<std::uint64_t>(c.integer("seed", 0));
    out.resolved = resolve(c, out.scenario, out.seed);
    out.fail_links = static_cast<int>(c.has("fail_links") ? c.integer("fail_links", 0) : 0);
    if (out.fail_links > out.resolved.swarm.count)
        c.fail("fail_links", "is more than the " + std::to_string(out.resolved.swarm.count) +
                                 " robots of the scenario");
    if (out.fail_links > 0)
        out.resolved = with_failed_links(out.resolved, out.fail_links);
    out.end = end_of(c, end);
    out.console = console_of(c, {});
    out.probes = probes_of(c, probes);
    if (!out.probes.empty() && out.probes.back().at_s >= out.end.time_limit_s)
        c.fail("probes", "a probe at " + sim_seconds(out.probes.back().at_s) +
                             " s is not before the trial's time limit of " +
                             sim_seconds(out.end.time_limit_s) + " s");
    c.finish();
    return out;
}

int condition_index(const StudyProtocol& p, JsonFields& f, const std::string& key,
                    const json& value) {
    const std::string name = value.is_string() ? value.get<std::string>() : std::string();
    for (std::size_t k = 0; k < p.conditions.size(); ++k) {
        if (p.conditions[k].name == name)
            return static_cast<int>(k);
    }
    f.fail(key, "names no condition: " + value.dump());
}

std::vector<int> condition_list(const StudyProtocol& p, JsonFields& f, const std::string& key,
                                std::size_t at_least) {
    const auto& list = f.array(key);
    if (list.size() < at_least || list.size() > 26)
        f.fail(key, "must list " + std::to_string(at_least) + " to 26 conditions");
    std::vector<int> out;
    for (const auto& v : list) {
        const int k = condition_index(p, f, key, v);
        if (std::find(out.begin(), out.end(), k) != out.end())
            f.fail(key, "lists " + v.dump() + " twice");
        out.push_back(k);
    }
    return out;
}

StudyBlock block_of(const StudyProtocol& p, const json& value, const std::string& path) {
    JsonFields b(value, path);
    StudyBlock out;
    out.name = name_at(b, "name");
    out.conditions = condition_list(p, b, "conditions", 1);
    out.repetitions = static_cast<int>(b.number_or("repetitions", 1, 1, 10));
    if (b.has("repetitions") && b.get("repetitions") != out.repetitions)
        b.fail("repetitions", "must be a whole number");
    const std::string order = b.has("order") ? b.string("order", 16) : "williams";
    if (order != "williams" && order != "as_listed")
        b.fail("order", "must be \"williams\" or \"as_listed\"");
    out.order = order == "williams" ? StudyBlock::Order::williams : StudyBlock::Order::as_listed;
    b.finish();
    return out;
}

FormItem item_of(const json& value, const std::string& path) {
    JsonFields f(value, path);
    FormItem item;
    item.id = name_at(f, "id");
    item.text = f.string("text", 2000);
    item.required = boolean_or(f, "required", true);
    const std::string kind = f.string("kind", 16);
    if (kind == "likert") {
        item.kind = FormItem::Kind::likert;
        item.points = static_cast<int>(f.number_or("points", 7, 2, 11));
    } else if (kind == "number") {
        item.kind = FormItem::Kind::number;
        item.min = f.number("min");
        item.max = f.number("max");
        if (item.max <= item.min)
            f.fail("max", "must be above min");
    } else if (kind == "choice") {
        item.kind = FormItem::Kind::choice;
        const auto& choices = f.array("choices");
        if (choices.size() < 2 || choices.size() > 20)
            f.fail("choices", "must hold 2 to 20 choices");
        for (const auto& c : choices) {
            if (!c.is_string() || c.get<std::string>().empty() || c.get<std::string>().size() > 200)
                f.fail("choices", "must be texts of 1-200 bytes");
            item.choices.push_back(c.get<std::string>());
        }
    } else {
        f.fail("kind", "must be \"likert\", \"number\" or \"choice\"");
    }
    f.finish();
    return item;
}

// The array `key` of `root` as form items (none when absent): 1 to 100, their ids distinct.
std::vector<FormItem> items_of(JsonFields& root, const std::string& key) {
    std::vector<FormItem> out;
    if (!root.has(key))
        return out;
    const auto& items = root.array(key);
    if (items.empty() || items.size() > 100)
        root.fail(key, "must hold 1 to 100 items");
    for (std::size_t k = 0; k < items.size(); ++k) {
        out.push_back(item_of(items[k], root.path_of(key) + "[" + std::to_string(k) + "]"));
        for (std::size_t j = 0; j < k; ++j)
            if (out[j].id == out[k].id)
                root.fail(key, "has the item id \"" + out[k].id + "\" twice");
    }
    return out;
}

std::vector<Form> forms_of(JsonFields& root) {
    std::vector<Form> forms;
    if (!root.has("forms"))
        return forms;
    auto all = root.object("forms");
    for (const auto& name : all.keys()) {
        if (!is_name(name) ||
            std::count(kBuiltInQuestionnaires.begin(), kBuiltInQuestionnaires.end(), name) > 0 ||
            name == "demographics" || name.starts_with("sa_probe"))
            all.fail(name,
                     "a form's name must be 1-64 of a-z, 0-9, '_', '-' and not nasa_tlx, sus, "
                     "demographics or sa_probe...");
        forms.push_back({name, items_of(all, name)});
    }
    return forms;
}

std::vector<std::string> questionnaire_list(JsonFields& f, const std::string& key,
                                            const std::vector<Form>& forms) {
    std::vector<std::string> out;
    if (!f.has(key))
        return out;
    for (const auto& v : f.array(key)) {
        const std::string name = v.is_string() ? v.get<std::string>() : std::string();
        const bool known =
            std::count(kBuiltInQuestionnaires.begin(), kBuiltInQuestionnaires.end(), name) > 0 ||
            std::any_of(forms.begin(), forms.end(),
                        [&](const Form& form) { return form.name == name; });
        if (!known)
            f.fail(key, "names no questionnaire: " + v.dump() +
                            " (nasa_tlx, sus, or a form of the protocol's \"forms\")");
        out.push_back(name);
    }
    return out;
}

BetweenFactor between_of(JsonFields& root) {
    auto f = root.object("between");
    BetweenFactor factor;
    factor.name = name_at(f, "name");
    auto groups = f.object("groups");
    for (const auto& name : groups.keys()) {
        if (!is_name(name))
            groups.fail(name, "a group's name must be 1-64 of a-z, 0-9, '_' and '-'");
        auto g = groups.object(name);
        factor.groups.push_back({name, console_of(g, {})});
        g.finish();
    }
    if (factor.groups.size() < 2 || factor.groups.size() > 8)
        f.fail("groups", "must hold 2 to 8 groups");
    f.finish();
    return factor;
}

StudyProtocol protocol_of(const json& doc) {
    JsonFields root(doc, "");
    StudyProtocol p;
    p.name = name_at(root, "study");
    p.title = root.string("title", 200);
    p.consent = root.string("consent", kMaxText);
    p.instructions = root.string("instructions", kMaxText);
    p.seed = static_cast<std::uint64_t>(root.integer("seed", 0));
    const TrialEnd end = end_of(root, {});
    const auto probes = probes_of(root, {});
    auto conditions = root.object("conditions");
    for (const auto& name : conditions.keys()) {
        if (!is_name(name))
            conditions.fail(name, "a condition's name must be 1-64 of a-z, 0-9, '_' and '-'");
        p.conditions.push_back(condition_of(conditions, name, end, probes));
    }
    if (p.conditions.empty())
        root.fail("conditions", "must hold at least one condition");
    p.training = root.has("training") ? condition_list(p, root, "training", 0) : std::vector<int>{};
    const auto& blocks = root.array("blocks");
    if (blocks.empty() || blocks.size() > 20)
        root.fail("blocks", "must hold 1 to 20 blocks");
    for (std::size_t k = 0; k < blocks.size(); ++k)
        p.blocks.push_back(block_of(p, blocks[k], "blocks[" + std::to_string(k) + "]"));
    p.forms = forms_of(root);
    p.demographics = items_of(root, "demographics");
    if (root.has("questionnaires")) {
        auto q = root.object("questionnaires");
        p.questionnaires.after_trial = questionnaire_list(q, "after_trial", p.forms);
        p.questionnaires.after_block = questionnaire_list(q, "after_block", p.forms);
        p.questionnaires.after_study = questionnaire_list(q, "after_study", p.forms);
        q.finish();
    }
    if (root.has("between"))
        p.between = between_of(root);
    root.finish();
    p.hash = fnv1a_hex(doc.dump());
    return p;
}

}  // namespace

StudyProtocol parse_study(std::string_view json_text, std::string_view source) {
    const json doc = json::parse(json_text, nullptr, false);
    if (doc.is_discarded())
        throw StudyError(std::string(source) + ": not JSON");
    try {
        return protocol_of(doc);
    } catch (const JsonFieldError& e) {
        throw StudyError(std::string(source) + ": " + e.text());
    }
}

StudyProtocol load_study(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw StudyError(path + ": cannot be read");
    std::ostringstream text;
    text << in.rdbuf();
    return parse_study(text.str(), path);
}

}  // namespace server
