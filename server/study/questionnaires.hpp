#pragma once
// The questionnaires of a study and how answers to them are checked and scored: NASA-TLX raw (six
// subscales, 0-100 in steps of 5, scored as their mean), the System Usability Scale (ten items
// 1-5, scored 0-100) and the protocol's own forms (studies/README.md). Every answer is kept item by
// item; an answer that is missing where required, or outside its item's range, throws StudyError
// naming the item.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "study/study_protocol.hpp"

namespace server {

// A questionnaire's items, by its name: "nasa_tlx", "sus", "demographics" (the protocol's
// demographic items, asked with the consent), or a form of `protocol`. Throws
// StudyError for a name that is neither.
std::vector<FormItem> questionnaire_items(const std::string& name, const StudyProtocol& protocol);

struct ScoredAnswers {
    std::map<std::string, double> items;  // item id -> the answer (a choice: its index from 0)
    std::optional<double> score;          // nasa_tlx: the raw TLX, 0-100; sus: 0-100; forms: none
};

// `answers`: item id -> the given value (a number; a choice's text for a choice item). Items not
// answered are left out; an id the questionnaire does not have is an error too.
ScoredAnswers score_answers(const std::string& name, const StudyProtocol& protocol,
                            const std::map<std::string, std::string>& answers);

}  // namespace server
