// Maps each topic message type to its generated Fast DDS type support (PubSubTypeOf<Msg>::type).
#pragma once

#include "idl/lcerlPubSubTypes.h"

namespace lcerl::dds {

template <typename Msg>
struct PubSubTypeOf;

template <> struct PubSubTypeOf<msg::ActorWeights> { using type = msg::ActorWeightsPubSubType; };
template <> struct PubSubTypeOf<msg::TransitionBatch> { using type = msg::TransitionBatchPubSubType; };
template <> struct PubSubTypeOf<msg::Task> { using type = msg::TaskPubSubType; };
template <> struct PubSubTypeOf<msg::TaskResult> { using type = msg::TaskResultPubSubType; };
template <> struct PubSubTypeOf<msg::StateSampleRequest> { using type = msg::StateSampleRequestPubSubType; };
template <> struct PubSubTypeOf<msg::StateSampleReply> { using type = msg::StateSampleReplyPubSubType; };
template <> struct PubSubTypeOf<msg::SgdChildRequest> { using type = msg::SgdChildRequestPubSubType; };
template <> struct PubSubTypeOf<msg::LearnerCommand> { using type = msg::LearnerCommandPubSubType; };
template <> struct PubSubTypeOf<msg::LearnerReport> { using type = msg::LearnerReportPubSubType; };
template <> struct PubSubTypeOf<msg::RunControl> { using type = msg::RunControlPubSubType; };
template <> struct PubSubTypeOf<msg::LearnerStatus> { using type = msg::LearnerStatusPubSubType; };
template <> struct PubSubTypeOf<msg::WorkerStatus> { using type = msg::WorkerStatusPubSubType; };
template <> struct PubSubTypeOf<msg::CoordinatorStatus> { using type = msg::CoordinatorStatusPubSubType; };

}  // namespace lcerl::dds
