// Maps each topic message type to its Fast DDS type support (PubSubTypeOf<Msg>::type): the generated one, guarded
// (guarded_type_support.h).
#pragma once

#include "common/dds/guarded_type_support.h"
#include "idl/lcerlPubSubTypes.h"

namespace lcerl::dds {

template <typename Msg>
struct PubSubTypeOf;

template <> struct PubSubTypeOf<msg::ActorWeights> { using type = GuardedPubSubType<msg::ActorWeightsPubSubType>; };
template <> struct PubSubTypeOf<msg::TransitionBatch> { using type = GuardedPubSubType<msg::TransitionBatchPubSubType>; };
template <> struct PubSubTypeOf<msg::Task> { using type = GuardedPubSubType<msg::TaskPubSubType>; };
template <> struct PubSubTypeOf<msg::TaskResult> { using type = GuardedPubSubType<msg::TaskResultPubSubType>; };
template <> struct PubSubTypeOf<msg::StateSampleRequest> { using type = GuardedPubSubType<msg::StateSampleRequestPubSubType>; };
template <> struct PubSubTypeOf<msg::StateSampleReply> { using type = GuardedPubSubType<msg::StateSampleReplyPubSubType>; };
template <> struct PubSubTypeOf<msg::SgdChildRequest> { using type = GuardedPubSubType<msg::SgdChildRequestPubSubType>; };
template <> struct PubSubTypeOf<msg::LearnerCommand> { using type = GuardedPubSubType<msg::LearnerCommandPubSubType>; };
template <> struct PubSubTypeOf<msg::LearnerReport> { using type = GuardedPubSubType<msg::LearnerReportPubSubType>; };
template <> struct PubSubTypeOf<msg::RunControl> { using type = GuardedPubSubType<msg::RunControlPubSubType>; };
template <> struct PubSubTypeOf<msg::LearnerStatus> { using type = GuardedPubSubType<msg::LearnerStatusPubSubType>; };
template <> struct PubSubTypeOf<msg::WorkerStatus> { using type = GuardedPubSubType<msg::WorkerStatusPubSubType>; };
template <> struct PubSubTypeOf<msg::CoordinatorStatus> { using type = GuardedPubSubType<msg::CoordinatorStatusPubSubType>; };

}  // namespace lcerl::dds
