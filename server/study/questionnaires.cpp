#include "study/questionnaires.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace server {

namespace {

// NASA-TLX's six subscales (Hart and Staveland), each rated 0-100 in steps of 5.
std::vector<FormItem> nasa_tlx() {
    const std::vector<std::pair<std::string, std::string>> scales = {
        {"mental", "Mental demand: how mentally demanding was the task?"},
        {"physical", "Physical demand: how physically demanding was the task?"},
        {"temporal", "Temporal demand: how hurried or rushed was the pace of the task?"},
        {"performance", "Performance: how successful were you in doing what you were asked?"},
        {"effort", "Effort: how hard did you have to work to reach your level of performance?"},
        {"frustration", "Frustration: how insecure, discouraged, irritated or stressed were you?"}};
    std::vector<FormItem> items;
    for (const auto& [id, text] : scales) {
        FormItem item;
        item.id = id;
        item.kind = FormItem::Kind::number;
        item.text = text;
        item.min = 0;
        item.max = 100;
        items.push_back(item);
    }
    return items;
}

// The System Usability Scale (Brooke): ten statements, 1 (strongly disagree) to 5 (strongly agree).
std::vector<FormItem> sus() {
    const std::vector<std::string> statements = {
        "I think that I would like to use this system frequently.",
        "I found the system unnecessarily complex.",
        "I thought the system was easy to use.",
        "I think that I would need the support of a technical person to be able to use this "
        "system.",
        "I found the various functions in this system were well integrated.",
        "I thought there was too much inconsistency in this system.",
        "I would imagine that most people would learn to use this system very quickly.",
        "I found the system very cumbersome to use.",
        "I felt very confident using the system.",
        "I needed to learn a lot of things before I could get going with this system."};
    std::vector<FormItem> items;
    for (std::size_t k = 0; k < statements.size(); ++k) {
        FormItem item;
        item.id = "q" + std::to_string(k + 1);
        item.kind = FormItem::Kind::likert;
        item.points = 5;
        item.text = statements[k];
        items.push_back(item);
    }
    return items;
}

[[noreturn]] void refuse(const std::string& name, const std::string& id, const std::string& why) {
    throw StudyError(name + "." + id + ": " + why);
}

double number_in(const std::string& name, const FormItem& item, const std::string& text, double lo,
                 double hi) {
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !std::isfinite(value) || value < lo || value > hi)
        refuse(name, item.id,
               "must be a number from " + std::to_string(lo) + " to " + std::to_string(hi) +
                   ", not '" + text + "'");
    return value;
}

double answer_value(const std::string& name, const FormItem& item, const std::string& text) {
    switch (item.kind) {
        case FormItem::Kind::likert: {
            const double v = number_in(name, item, text, 1, item.points);
            if (v != std::floor(v))
                refuse(name, item.id, "must be a whole point of the scale");
            return v;
        }
        case FormItem::Kind::number: {
            const double v = number_in(name, item, text, item.min, item.max);
            if (name == "nasa_tlx" && std::fmod(v, 5) != 0)
                refuse(name, item.id, "must be in steps of 5");
            return v;
        }
        case FormItem::Kind::choice: {
            const auto found = std::find(item.choices.begin(), item.choices.end(), text);
            if (found == item.choices.end())
                refuse(name, item.id, "must be one of the item's choices, not '" + text + "'");
            return static_cast<double>(found - item.choices.begin());
        }
    }
    refuse(name, item.id, "has no kind");
}

std::optional<double> score_of(const std::string& name, const std::map<std::string, double>& a) {
    if (name == "nasa_tlx") {
        double sum = 0;
        for (const auto& [id, v] : a)
            sum += v;
        return sum / 6;
    }
    if (name == "sus") {
        double sum = 0;
        for (int k = 1; k <= 10; ++k) {
            const double v = a.at("q" + std::to_string(k));
            sum += k % 2 == 1 ? v - 1 : 5 - v;  // odd items are positive, even ones negative
        }
        return sum * 2.5;
    }
    return std::nullopt;
}

}  // namespace

std::vector<FormItem> questionnaire_items(const std::string& name, const StudyProtocol& protocol) {
    if (name == "nasa_tlx")
        return nasa_tlx();
    if (name == "sus")
        return sus();
    if (name == "demographics")
        return protocol.demographics;
    for (const auto& form : protocol.forms) {
        if (form.name == name)
            return form.items;
    }
    throw StudyError("no questionnaire '" + name +
                     "' (nasa_tlx, sus, demographics, or a form of the protocol)");
}

ScoredAnswers score_answers(const std::string& name, const StudyProtocol& protocol,
                            const std::map<std::string, std::string>& answers) {
    const auto items = questionnaire_items(name, protocol);
    for (const auto& [id, text] : answers) {
        if (std::none_of(items.begin(), items.end(), [&](const FormItem& i) { return i.id == id; }))
            refuse(name, id, "is not an item of this questionnaire");
    }
    ScoredAnswers scored;
    for (const auto& item : items) {
        const auto given = answers.find(item.id);
        if (given == answers.end()) {
            if (item.required)
                refuse(name, item.id, "must be answered");
            continue;
        }
        scored.items[item.id] = answer_value(name, item, given->second);
    }
    scored.score = score_of(name, scored.items);
    return scored;
}

}  // namespace server
