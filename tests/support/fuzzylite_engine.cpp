#include "fuzzylite_engine.hpp"

#include <fl/Headers.h>

namespace testing_support {
namespace {

template <class Variable>
Variable* add_terms(Variable* variable, const char* name,
                    const std::vector<sim::FuzzyTerm>& terms) {
    variable->setName(name);
    variable->setRange(0.0, 1.0);
    for (const auto& t : terms) {
        variable->addTerm(new fl::Triangle(t.name, t.shape.a, t.shape.b, t.shape.c));
    }
    return variable;
}

}  // namespace

FuzzyliteController::FuzzyliteController(const sim::FuzzyDef& def, int resolution)
    : engine_(std::make_unique<fl::Engine>()) {
    engine_->addInputVariable(add_terms(new fl::InputVariable, "distance", def.distance));
    engine_->addInputVariable(add_terms(new fl::InputVariable, "separation", def.separation));
    auto* out = add_terms(new fl::OutputVariable, "integrity", def.integrity);
    out->setAggregation(new fl::Maximum);
    out->setDefuzzifier(new fl::Centroid(resolution));
    out->setDefaultValue(0.0);
    engine_->addOutputVariable(out);
    auto* rules = new fl::RuleBlock;
    rules->setConjunction(new fl::Minimum);
    rules->setDisjunction(new fl::Maximum);
    rules->setImplication(new fl::Minimum);
    rules->setActivation(new fl::General);
    for (const auto& r : def.rules) {
        std::string text = "if ";
        if (r.distance)
            text += "distance is " + def.distance[*r.distance].name;
        if (r.distance && r.separation)
            text += " and ";
        if (r.separation)
            text += "separation is " + def.separation[*r.separation].name;
        text += " then integrity is " + def.integrity[r.integrity].name;
        rules->addRule(fl::Rule::parse(text, engine_.get()));
    }
    engine_->addRuleBlock(rules);
}

FuzzyliteController::~FuzzyliteController() = default;

double FuzzyliteController::integrity(double distance, double separation) {
    engine_->getInputVariable(0)->setValue(distance);
    engine_->getInputVariable(1)->setValue(separation);
    engine_->process();
    return engine_->getOutputVariable(0)->getValue();
}

}  // namespace testing_support
