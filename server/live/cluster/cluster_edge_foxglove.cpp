// An edge's Foxglove clients: admitted by asking the mission's node (which checks the token),
// then joined to the node's mission as relayed members that get the Foxglove extras.
#include "live/cluster/cluster_edge_impl.hpp"

namespace server {

// A mission of a node, for a Foxglove client of this edge.
class ClusterEdge::Impl::EdgeFoxgloveMission : public FoxgloveMission {
public:
    EdgeFoxgloveMission(std::weak_ptr<Impl> edge, EdgeRoute route, std::string join,
                        proto::MissionInfo info, sim::Scenario scenario)
        : edge_(std::move(edge)),
          route_(std::move(route)),
          join_(std::move(join)),
          info_(std::move(info)),
          scenario_(std::move(scenario)) {}

    const proto::MissionInfo& info() const override { return info_; }
    const sim::Scenario& scenario() const override { return scenario_; }
    void join(MissionMember member, std::function<void(const std::string&)> gone) override {
        if (auto edge = edge_.lock())
            edge->join_foxglove(member.id, route_, member.client, std::move(gone), join_);
    }
    void leave(std::int64_t client) override {
        if (auto edge = edge_.lock())
            edge->forget(client);
    }
    void teleop(std::int64_t client, const proto::Command& command) override {
        if (auto edge = edge_.lock())
            edge->forward(client, proto::encode_client_message(command), "tele");
    }

private:
    std::weak_ptr<Impl> edge_;
    const EdgeRoute route_;
    const std::string join_;  // the join the node checks again: the mission and the token
    const proto::MissionInfo info_;
    const sim::Scenario scenario_;
};

FoxgloveAdmission ClusterEdge::Impl::admit_foxglove(const proto::Hello& hello,
                                                    const std::optional<std::string>& token) {
    FoxgloveAdmission admission;
    std::string problem;
    const auto where = route(hello, problem);
    if (!where) {
        // The route's reasons name the hello's fields; a Foxglove client gave them in the URL.
        std::string message = json::parse(problem, nullptr, false).value("message", problem);
        if (message.starts_with("hello."))
            message.erase(0, 6);
        admission.status = 404;
        admission.error = std::move(message);
        return admission;
    }
    const std::string join = encode_foxglove_join({where->mission, token});
    std::optional<std::string> answer;
    link.request_parts(subjects::foxglove_admission(where->node), join, 10000,
                       [&](std::string_view part) {
                           answer = std::string(part);
                           return false;
                       });
    if (!answer) {
        admission.status = 504;
        admission.error = "node " + where->node + " did not answer within 10 s";
        return admission;
    }
    auto relayed = decode_foxglove_admission(*answer);
    admission.status = relayed.status;
    admission.error = relayed.error;
    if (relayed.status != 200)
        return admission;
    try {
        admission.mission = std::make_shared<EdgeFoxgloveMission>(
            weak_from_this(), *where, join, std::move(relayed.info),
            sim::parse_scenario(relayed.scenario_json, "the node's scenario"));
        admission.operator_role = relayed.operator_role;
    } catch (const std::exception& e) {
        admission.status = 502;
        admission.error = std::string("the node's scenario does not load here: ") + e.what();
    }
    return admission;
}

void ClusterEdge::Impl::join_foxglove(std::int64_t client, const EdgeRoute& route,
                                      std::weak_ptr<MissionClient> to,
                                      std::function<void(const std::string&)> gone,
                                      const std::string& join) {
    std::lock_guard lock(mutex);
    if (const auto found = clients.find(client); found != clients.end())
        erase_client(found);
    auto& c = clients[client];
    c.to = std::move(to);
    c.gone = std::move(gone);
    c.foxglove = true;
    place(client, c, route, false);
    send(client, route.node, join, "fox");
}

}  // namespace server
