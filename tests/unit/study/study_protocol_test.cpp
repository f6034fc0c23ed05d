// Study protocols read strictly: the shipped examples, and each kind of mistake named by its path.
#include "study/study_protocol.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "sim/simulation.hpp"

using namespace server;
using nlohmann::json;

namespace {

const std::string kStudies = std::string(SWARM_SOURCE_DIR) + "/studies/";

json minimal() {
    return json::parse(R"({
      "study": "s", "title": "t", "consent": "c", "instructions": "i", "seed": 1,
      "conditions": {"a": {"scenario": "two_obstacles", "seed": 5},
                     "b": {"scenario": "two_obstacles", "seed": 5, "fail_links": 5}},
      "blocks": [{"name": "main", "conditions": ["a", "b"]}]
    })");
}

std::string problem_with(const json& doc) {
    try {
        parse_study(doc.dump(), "p.json");
    } catch (const StudyError& e) {
        return e.what();
    }
    return "no problem";
}

}  // namespace

TEST(StudyProtocol, TheShippedExamplesReadWithTheirConditionsBlocksAndDesign) {
    const auto fig6 = load_study(kStudies + "fig6_links_down.json");
    ASSERT_EQ(fig6.conditions.size(), 5u);
    EXPECT_EQ(fig6.training.size(), 1u);
    ASSERT_EQ(fig6.blocks.size(), 1u);
    EXPECT_EQ(fig6.blocks[0].conditions.size(), 4u);
    EXPECT_EQ(fig6.blocks[0].order, StudyBlock::Order::williams);
    for (const auto& c : fig6.conditions) {
        EXPECT_EQ(c.resolved.seed, c.seed) << c.name << ": the protocol's seed is the scenario's";
    }
    EXPECT_EQ(fig6.questionnaires.after_trial, std::vector<std::string>{"nasa_tlx"});
    EXPECT_FALSE(fig6.between);
    EXPECT_EQ(fig6.hash.size(), 16u);

    const auto radio = load_study(kStudies + "radio_latency.json");
    ASSERT_TRUE(radio.between);
    EXPECT_EQ(radio.between->groups.size(), 2u);
    EXPECT_EQ(radio.between->groups[0].name, "ghost_off") << "groups in the order of their names";
    EXPECT_FALSE(radio.between->groups[0].console.ghost);
    EXPECT_TRUE(radio.between->groups[1].console.ghost);
    ASSERT_EQ(radio.forms.size(), 1u);
    EXPECT_EQ(radio.forms[0].items[1].kind, FormItem::Kind::choice);
    const auto slow = std::find_if(radio.conditions.begin(), radio.conditions.end(),
                                   [](const auto& c) { return c.name == "latency_1000"; });
    ASSERT_NE(slow, radio.conditions.end());
    ASSERT_TRUE(slow->resolved.control.link);
    EXPECT_NE(fig6.hash, radio.hash);

    ASSERT_EQ(fig6.demographics.size(), 2u);
    EXPECT_EQ(fig6.demographics[0].id, "age");
    EXPECT_FALSE(fig6.demographics[0].required);
    for (const auto& c : fig6.conditions)
        EXPECT_TRUE(c.probes.empty()) << c.name;
    for (const auto& c : radio.conditions) {
        ASSERT_EQ(c.probes.size(), 2u) << c.name << ": the protocol's probes, in every condition";
        EXPECT_EQ(c.probes[0].at_s, 40);
        EXPECT_TRUE(c.probes[1].cut_off && c.probes[1].centre);
    }
}

TEST(StudyProtocol, AConditionsOwnProbesReplaceTheProtocolsAndAnEmptyListHasNone) {
    json doc = minimal();
    doc["probes"] = {{{"at_s", 30}, {"ask", {"cut_off", "centre"}}}};
    doc["conditions"]["a"]["probes"] = json::array();
    doc["conditions"]["b"]["probes"] = {{{"at_s", 5.5}, {"ask", {"centre"}}},
                                        {{"at_s", 60}, {"ask", {"cut_off"}}}};
    doc["conditions"]["c"] = {{"scenario", "open_field"}, {"seed", 2}};
    doc["blocks"][0]["conditions"] = {"a", "b", "c"};
    const auto p = parse_study(doc.dump());
    ASSERT_EQ(p.conditions.size(), 3u);
    EXPECT_TRUE(p.conditions[0].probes.empty());
    ASSERT_EQ(p.conditions[1].probes.size(), 2u);
    EXPECT_EQ(p.conditions[1].probes[0].at_s, 5.5);
    EXPECT_FALSE(p.conditions[1].probes[0].cut_off);
    EXPECT_TRUE(p.conditions[1].probes[0].centre);
    EXPECT_TRUE(p.conditions[1].probes[1].cut_off);
    EXPECT_FALSE(p.conditions[1].probes[1].centre);
    ASSERT_EQ(p.conditions[2].probes.size(), 1u);
    EXPECT_EQ(p.conditions[2].probes[0].at_s, 30);
}

TEST(StudyProtocol, EveryMistakeIsNamedByItsPath) {
    EXPECT_EQ(problem_with(minimal()), "no problem");
    struct Case {
        std::function<void(json&)> spoil;
        std::string named;
    };
    const std::vector<Case> cases = {
        {[](json& d) { d["colour"] = "red"; }, "colour"},
        {[](json& d) { d.erase("consent"); }, "consent"},
        {[](json& d) { d["study"] = "Has Spaces"; }, "study: must be 1-64"},
        {[](json& d) { d["seed"] = -1; }, "seed"},
        {[](json& d) { d["conditions"]["a"]["speed"] = 2; }, "conditions.a.speed"},
        {[](json& d) { d["conditions"]["a"]["scenario"] = "nowhere"; }, "conditions.a.scenario"},
        {[](json& d) { d["conditions"]["b"]["fail_links"] = 11; },
         "conditions.b.fail_links: is more than the 10 robots"},
        {[](json& d) {
             d["conditions"]["a"]["link"] = {{"range_m", 5}};
         },
         "conditions.a.link"},
        {[](json& d) {
             d["conditions"]["a"]["end"] = {{"time_limit_s", 0}};
         },
         "conditions.a.end.time_limit_s"},
        {[](json& d) {
             d["conditions"]["a"]["console"] = {{"ghost", "yes"}};
         },
         "conditions.a.console.ghost: must be true or false"},
        {[](json& d) { d["conditions"] = json::object(); }, "conditions: must hold"},
        {[](json& d) {
             d["blocks"][0]["conditions"] = {"a", "c"};
         },
         "blocks[0].conditions: names no condition: \"c\""},
        {[](json& d) {
             d["blocks"][0]["conditions"] = {"a", "a"};
         },
         "blocks[0].conditions: lists"},
        {[](json& d) { d["blocks"][0]["order"] = "random"; }, "blocks[0].order"},
        {[](json& d) { d["blocks"][0]["repetitions"] = 1.5; }, "blocks[0].repetitions"},
        {[](json& d) { d["blocks"] = json::array(); }, "blocks: must hold 1 to 20"},
        {[](json& d) { d["training"] = {"z"}; }, "training: names no condition"},
        {[](json& d) {
             d["questionnaires"] = {{"after_trial", {"tlx"}}};
         },
         "questionnaires.after_trial: names no questionnaire: \"tlx\""},
        {[](json& d) {
             d["forms"] = {{"f", {{{"id", "q"}, {"kind", "slider"}, {"text", "?"}}}}};
         },
         "forms.f[0].kind"},
        {[](json& d) {
             d["forms"] = {
                 {"f", {{{"id", "q"}, {"kind", "number"}, {"text", "?"}, {"min", 5}, {"max", 1}}}}};
         },
         "forms.f[0].max: must be above min"},
        {[](json& d) {
             d["forms"] = {{"sus", {{{"id", "q"}, {"kind", "likert"}, {"text", "?"}}}}};
         },
         "forms.sus"},
        {[](json& d) {
             d["between"] = {{"name", "g"}, {"groups", {{"only", json::object()}}}};
         },
         "between.groups: must hold 2 to 8"},
        {[](json& d) {
             d["forms"] = {{"demographics", {{{"id", "q"}, {"kind", "likert"}, {"text", "?"}}}}};
         },
         "forms.demographics"},
        {[](json& d) {
             d["demographics"] = {{{"id", "age"}, {"kind", "number"}, {"text", "?"}, {"min", 1}}};
         },
         "demographics[0].max"},
        {[](json& d) {
             d["demographics"] = {{{"id", "a"}, {"kind", "likert"}, {"text", "?"}},
                                  {{"id", "a"}, {"kind", "likert"}, {"text", "?"}}};
         },
         "demographics: has the item id \"a\" twice"},
        {[](json& d) {
             d["probes"] = {{{"at_s", 0}, {"ask", {"centre"}}}};
         },
         "probes[0].at_s"},
        {[](json& d) {
             d["probes"] = {{{"at_s", 9}, {"ask", {"centre"}}}, {{"at_s", 8}, {"ask", {"centre"}}}};
         },
         "probes[1].at_s: must be later than the probe before"},
        {[](json& d) {
             d["probes"] = {{{"at_s", 9}, {"ask", json::array()}}};
         },
         "probes[0].ask"},
        {[](json& d) {
             d["probes"] = {{{"at_s", 9}, {"ask", {"centre", "centre"}}}};
         },
         "probes[0].ask: must list \"cut_off\" and/or \"centre\", each once"},
        {[](json& d) {
             d["probes"] = {{{"at_s", 9}, {"ask", {"speed"}}}};
         },
         "probes[0].ask"},
        {[](json& d) {
             d["probes"] = {{{"at_s", 9}, {"ask", {"centre"}}, {"hide", 1}}};
         },
         "probes[0].hide"},
        {[](json& d) { d["probes"] = json::array({json::object()}); }, "probes[0].at_s"},
        {[](json& d) {
             d["probes"] = {{{"at_s", 200}, {"ask", {"centre"}}}};  // the default limit is 180 s
         },
         "conditions.a.probes: a probe at 200 s is not before the trial's time limit of 180 s"},
        {[](json& d) {
             d["conditions"]["b"]["probes"] = json::array();
             for (int k = 1; k <= 11; ++k)
                 d["conditions"]["b"]["probes"].push_back({{"at_s", k}, {"ask", {"centre"}}});
         },
         "conditions.b.probes: must hold at most 10"},
    };
    for (const auto& c : cases) {
        json doc = minimal();
        c.spoil(doc);
        const auto problem = problem_with(doc);
        EXPECT_NE(problem.find("p.json: "), std::string::npos) << problem;
        EXPECT_NE(problem.find(c.named), std::string::npos)
            << "expected '" << c.named << "' in: " << problem;
    }
    EXPECT_NE(problem_with(json("not an object")).find("must be an object"), std::string::npos);
    EXPECT_THROW(parse_study("{not json", "p.json"), StudyError);
    EXPECT_THROW(load_study("/nonexistent/study.json"), StudyError);
}

TEST(StudyProtocol, AConditionsFailedLinksAreThoseRunChoosesAndTheyAreInItsScenarioText) {
    const auto fig6 = load_study(kStudies + "fig6_links_down.json");
    for (const auto& c : fig6.conditions) {
        sim::Scenario expected = sim::load_shipped_scenario(c.scenario);
        expected.seed = c.seed;
        sim::fail_links_from_seed(expected, c.fail_links);
        EXPECT_EQ(c.resolved.control.failed_links, expected.control.failed_links) << c.name;
        // What a trial records is the scenario's text: read again, it has the same links down.
        EXPECT_EQ(sim::parse_scenario(c.resolved.source_json).control.failed_links,
                  expected.control.failed_links)
            << c.name;
        EXPECT_EQ(static_cast<int>(c.resolved.control.failed_links.size()), c.fail_links);
    }
}
