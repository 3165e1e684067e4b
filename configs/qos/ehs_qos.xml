<?xml version="1.0" encoding="UTF-8" ?>
<!--
  QoS of the EHS Rig, loaded by every process (ehs-plant, ehs-filter,
  ehs-controller, ehs-supervisor, ehs-rig, ehsctl). Override with --qos FILE or
  qos_profile_file in the rig config (idl/ehs_rig.proto).

  This file gives the policy kinds. The durations (deadline, liveliness lease
  and announcement, participant lease and announcement), the transports, the
  discovery mode and data-sharing come from the rig config and replace what is
  written here, so every number is validated in one place
  (services/pubsub/dds_participant.cpp applies them).

  Profile names are fixed (services/pubsub/qos_profiles.h).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="ehs_participant">
      <rtps>
        <builtin>
          <discovery_config>
            <!-- Replaced by timing.participant_lease_s / _announcement_s. -->
            <leaseDuration><sec>1</sec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!--
      Loop topics (sensor sample, filtered state, valve request, valve command):
      one sample per period. BEST_EFFORT: a late sample is worth less than the
      next one, and lockstep re-sends a lost one (timing.lockstep_resend_s).
      Writer history 8 rather than 1: with data-sharing, depth 1 lost 10-25 of
      10 000 samples in the measurements (docs/distributed-rig.md).
    -->
    <data_writer profile_name="ehs_loop_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness><kind>AUTOMATIC</kind></liveliness>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
    </data_writer>
    <data_reader profile_name="ehs_loop_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness><kind>AUTOMATIC</kind></liveliness>
      </qos>
    </data_reader>

    <!--
      The valve request: the loop profile with MANUAL_BY_PARTICIPANT liveliness,
      asserted by the controller's own loop and by every write. Fast DDS 2.9.1
      keeps every reader of one liveliness kind in a participant alive while
      any writer of that kind is (eProsima/Fast-DDS#4373): the supervisor reads
      the plant's AUTOMATIC sensor samples too, so the request needs a kind of
      its own for a dead controller to be seen within the lease.
    -->
    <data_writer profile_name="ehs_request_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness><kind>MANUAL_BY_PARTICIPANT</kind></liveliness>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
    </data_writer>
    <data_reader profile_name="ehs_request_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness><kind>MANUAL_BY_PARTICIPANT</kind></liveliness>
      </qos>
    </data_reader>

    <!--
      State topics (supervisor status, mode acks, timing stats, service state):
      RELIABLE + TRANSIENT_LOCAL so a late client sees the current value at once.
      Heartbeat every 100 ms instead of Fast DDS's 3 s: a sample lost on the
      way (a full shared-memory port on a loaded host) is repaired, and
      acknowledged, within one period; a stopping service waits for the
      acknowledgement of its final reports (with 3 s that wait always ran
      out). State topics travel without data-sharing
      (services/pubsub/dds_participant.cpp says why).
    -->
    <data_writer profile_name="ehs_state_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="ehs_state_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>

    <!-- Operator commands (mode commands): RELIABLE, VOLATILE (an old command is no command). -->
    <data_writer profile_name="ehs_command_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="ehs_command_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
  </profiles>
</dds>
