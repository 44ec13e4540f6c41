<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Profile names (the code looks them up by these names):
    participant   "mwd_participant"
    per topic T in mwd/raw_sample, mwd/attitude, mwd/mag_calibration, mwd/survey_station,
    mwd/service_health, mwd/rig_depth:
      data_writer "T.writer"          e.g. "mwd/raw_sample.writer"
      data_reader "T.reader"          e.g. "mwd/raw_sample.reader"
    and "mwd/attitude.latest.reader" (TRANSIENT_LOCAL: the latest solution of each tool on join),
    "T.recorder.reader" for every topic T (mwd-record: KEEP_ALL),
    and for mwd/attitude_history (the solver's kept attitudes, apart from the live topic)
    "mwd/attitude_history.writer" (KEEP_LAST 500 per tool, 5 s at 100 Hz) and
    "mwd/attitude_history.reader" (TRANSIENT_LOCAL: the whole kept history on join; the gateway
    opens one for a few seconds when it may have missed attitudes: at start, on a sequence jump,
    on a new writer). Nobody reads it in steady state, so its depth costs the live path nothing.
  Every topic is keyed by tool (or service): resource limits allow 1000 instances (Fast DDS's
  default is 10, which would refuse the eleventh tool's samples).
  Topic names, type names and the IDL: idl/mwd/*.idl. Keep the endpoint profiles of
  mwd_single_host.xml and mwd_test_loopback.xml identical; only the participant differs.

  mwd_single_host.xml: the default of every service (built into the binaries; used when no
  qos_file is given). Shared memory between processes of one host, UDPv4 (multicast discovery)
  to reach other hosts of the same domain.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>mwd_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>mwd_udpv4</transport_id>
        <type>UDPv4</type>
        <!-- a tick of 100 tools is 100 datagrams at once: the OS default (208 KiB) holds two ticks -->
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <!-- at most 1200 bytes a datagram (QUIC's choice), below the MTU of any link, tunnels
             included: the IP layer splits a larger one, and a datagram is lost when any one of
             its pieces is. At 30 % loss Fast DDS's repairs, many samples a datagram, then never
             got through, and the gateway lost solutions (docs/RIG.md, "A cut cable, loss"). -->
        <maxMessageSize>1200</maxMessageSize>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="mwd_participant">
      <rtps>
        <builtin>
          <!-- A participant that dies without a goodbye (SIGKILL, power loss) is forgotten
               after 3 s, not Fast DDS's default 20 s: until then its proxy holds the ports a
               restarted process reuses, and the restarted one receives nothing. -->
          <discovery_config>
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <userTransports>
          <transport_id>mwd_shm</transport_id>
          <transport_id>mwd_udpv4</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- mwd/raw_sample: every sample matters to the solver and the recorder; a bounded history
         per tool keeps a slow reader from stalling the writer forever. -->
    <data_writer profile_name="mwd/raw_sample.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos>
        <resourceLimitsQos><max_instances>1000</max_instances><max_samples_per_instance>100</max_samples_per_instance><max_samples>100000</max_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <!-- A heartbeat every 100 ms, not Fast DDS's 3 s: a reader on a lossy link asks for
           what it missed at once (at 30 % loss the 3 s default stalls the stream). -->
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <!-- Readers that must lose nothing (the solver's raw samples, the gateway's attitudes and
         stations) keep every sample until taken (KEEP_ALL, 1000 per instance). A KEEP_LAST
         reader that falls behind, a process frozen for seconds, refills from the writer's
         history out of order and silently drops, as acknowledged, every repaired sample older
         than its oldest: after an 8 s freeze at 10 tools x 100 Hz the gateway logged about 600 of
         the 1000 solutions a second and never caught up. KEEP_ALL refuses instead of dropping, and the writer resends. -->
    <data_reader profile_name="mwd/raw_sample.reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos><max_instances>1000</max_instances><max_samples_per_instance>1000</max_samples_per_instance><max_samples>1000000</max_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>

    <!-- mwd/attitude: the live solutions. The writer keeps 100 per tool (what reliable
         delivery repairs from, 1 s at 100 Hz) TRANSIENT_LOCAL, so a late reader can get the
         latest solution of each tool (".latest"); ordinary readers stay VOLATILE. The deep
         history is on mwd/attitude_history: a writer's cost grows with what it keeps for a
         matched reader (its heartbeat walks the whole history every 100 ms; its per-reader
         state grows with what is unacknowledged), and 500 x 100 tools here lost 86 % of the
         samples at 100 tools x 100 Hz over UDP (docs/BENCHMARKS.md). -->
    <data_writer profile_name="mwd/attitude.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos>
        <resourceLimitsQos><max_instances>1000</max_instances><max_samples_per_instance>100</max_samples_per_instance><max_samples>100000</max_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <!-- sent by Fast DDS's own thread, many solutions a datagram: the solver's receive
             thread does not make two send calls per solution (one per reader) -->
        <publishMode><kind>ASYNCHRONOUS</kind></publishMode>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <!-- A heartbeat every 100 ms, not Fast DDS's 3 s: a reader on a lossy link asks for
           what it missed at once (at 30 % loss the 3 s default stalls the stream). -->
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <!-- mwd/attitude_history: the same solutions, 500 per tool, read only to catch up. -->
    <data_writer profile_name="mwd/attitude_history.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>500</depth></historyQos>
        <resourceLimitsQos><max_instances>1000</max_instances><max_samples_per_instance>500</max_samples_per_instance><max_samples>500000</max_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <!-- synchronous: with no reader matched (steady state) a write is a copy into the
             history and no system call; the live writer's thread would cost a wake-up each -->
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <!-- A heartbeat every 100 ms, not Fast DDS's 3 s: a reader on a lossy link asks for
           what it missed at once (at 30 % loss the 3 s default stalls the stream). -->
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="mwd/attitude.reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos><max_instances>1000</max_instances><max_samples_per_instance>1000</max_samples_per_instance><max_samples>1000000</max_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
    <data_reader profile_name="mwd/attitude.latest.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_instances>1000</max_instances><max_samples_per_instance>1</max_samples_per_instance><max_samples>1000</max_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>
    <data_reader profile_name="mwd/attitude_history.reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos><max_instances>1000</max_instances><max_samples_per_instance>1000</max_samples_per_instance><max_samples>1000000</max_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>

    <!-- mwd/mag_calibration: durable, the latest calibration of each tool reaches a solver
         that starts later. -->
    <data_writer profile_name="mwd/mag_calibration.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_instances>1000</max_instances><max_samples_per_instance>1</max_samples_per_instance><max_samples>1000</max_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="mwd/mag_calibration.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_instances>1000</max_instances><max_samples_per_instance>1</max_samples_per_instance><max_samples>1000</max_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>

    <!-- mwd/survey_station: durable, a late surveyor gets the recent stations of each tool. -->
    <data_writer profile_name="mwd/survey_station.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos>
        <resourceLimitsQos><max_instances>1000</max_instances><max_samples_per_instance>100</max_samples_per_instance><max_samples>100000</max_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <!-- A heartbeat every 100 ms, not Fast DDS's 3 s: a reader on a lossy link asks for
           what it missed at once (at 30 % loss the 3 s default stalls the stream). -->
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="mwd/survey_station.reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos><max_instances>1000</max_instances><max_samples_per_instance>1000</max_samples_per_instance><max_samples>1000000</max_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>

    <!-- mwd/service_health: periodic counters; only the newest few matter. -->
    <data_writer profile_name="mwd/service_health.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos>
        <resourceLimitsQos><max_instances>1000</max_instances><max_samples_per_instance>5</max_samples_per_instance><max_samples>5000</max_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="mwd/service_health.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos>
        <resourceLimitsQos><max_instances>1000</max_instances><max_samples_per_instance>5</max_samples_per_instance><max_samples>5000</max_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
    <!-- mwd/rig_depth: the rig's depth, durable: a solver that starts later gets the current
         depth of each well at once. -->
    <data_writer profile_name="mwd/rig_depth.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_instances>1000</max_instances><max_samples_per_instance>1</max_samples_per_instance><max_samples>1000</max_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="mwd/rig_depth.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_instances>1000</max_instances><max_samples_per_instance>1</max_samples_per_instance><max_samples>1000</max_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>
    <!-- The recorder's readers (mwd-record): every sample kept until it is written (KEEP_ALL,
         room for 1000 per instance, 10 s at 100 Hz), durability as the topic's readers. -->
    <data_reader profile_name="mwd/raw_sample.recorder.reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos><max_instances>1000</max_instances><max_samples_per_instance>1000</max_samples_per_instance><max_samples>1000000</max_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
    <data_reader profile_name="mwd/attitude.recorder.reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos><max_instances>1000</max_instances><max_samples_per_instance>1000</max_samples_per_instance><max_samples>1000000</max_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>
    <data_reader profile_name="mwd/mag_calibration.recorder.reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos><max_instances>1000</max_instances><max_samples_per_instance>1000</max_samples_per_instance><max_samples>1000000</max_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>
    <data_reader profile_name="mwd/survey_station.recorder.reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos><max_instances>1000</max_instances><max_samples_per_instance>1000</max_samples_per_instance><max_samples>1000000</max_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>
    <data_reader profile_name="mwd/service_health.recorder.reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos><max_instances>1000</max_instances><max_samples_per_instance>1000</max_samples_per_instance><max_samples>1000000</max_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
    <data_reader profile_name="mwd/rig_depth.recorder.reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos><max_instances>1000</max_instances><max_samples_per_instance>1000</max_samples_per_instance><max_samples>1000000</max_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>
    <!-- A rig with a hot-standby solver (bus: ownership: exclusive on every participant;
         docs/RIG.md): the solver's topics mwd/attitude and mwd/survey_station with EXCLUSIVE
         ownership, so every reader takes each tool's samples from one solver, the strongest
         alive (solver: ownership_strength). The bus names these "T.exclusive.X" for the
         profile "T.X" of an ordinary rig; the rest of each profile is the same. Liveliness
         MANUAL_BY_TOPIC (Fast DDS 2.9 asserts AUTOMATIC liveliness across participants, its
         issue 4373, so a dead solver's writer could look alive): the writer asserts
         with each write and every 10 ms between; a reader that hears nothing of the owner for
         the 50 ms lease takes the next solver's samples. The deadline (500 ms per tool, longer
         than the slowest tool's sample period) hands a tool over when its owner stops writing
         it but lives. -->
    <data_writer profile_name="mwd/attitude.exclusive.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos>
        <resourceLimitsQos><max_instances>1000</max_instances><max_samples_per_instance>100</max_samples_per_instance><max_samples>100000</max_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <!-- sent by Fast DDS's own thread, many solutions a datagram: the solver's receive
             thread does not make two send calls per solution (one per reader) -->
        <publishMode><kind>ASYNCHRONOUS</kind></publishMode>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>50000000</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>10000000</nanosec></announcement_period>
        </liveliness>
        <deadline><period><sec>0</sec><nanosec>500000000</nanosec></period></deadline>
      </qos>
    </data_writer>
    <data_writer profile_name="mwd/attitude_history.exclusive.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>500</depth></historyQos>
        <resourceLimitsQos><max_instances>1000</max_instances><max_samples_per_instance>500</max_samples_per_instance><max_samples>500000</max_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <!-- synchronous: with no reader matched (steady state) a write is a copy into the
             history and no system call; the live writer's thread would cost a wake-up each -->
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>50000000</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>10000000</nanosec></announcement_period>
        </liveliness>
        <deadline><period><sec>0</sec><nanosec>500000000</nanosec></period></deadline>
      </qos>
    </data_writer>
    <data_reader profile_name="mwd/attitude.exclusive.reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos><max_instances>1000</max_instances><max_samples_per_instance>1000</max_samples_per_instance><max_samples>1000000</max_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>50000000</nanosec></lease_duration>
        </liveliness>
        <deadline><period><sec>0</sec><nanosec>500000000</nanosec></period></deadline>
      </qos>
    </data_reader>
    <data_reader profile_name="mwd/attitude.exclusive.latest.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_instances>1000</max_instances><max_samples_per_instance>1</max_samples_per_instance><max_samples>1000</max_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>50000000</nanosec></lease_duration>
        </liveliness>
        <deadline><period><sec>0</sec><nanosec>500000000</nanosec></period></deadline>
      </qos>
    </data_reader>
    <data_reader profile_name="mwd/attitude_history.exclusive.reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos><max_instances>1000</max_instances><max_samples_per_instance>1000</max_samples_per_instance><max_samples>1000000</max_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>50000000</nanosec></lease_duration>
        </liveliness>
        <deadline><period><sec>0</sec><nanosec>500000000</nanosec></period></deadline>
      </qos>
    </data_reader>
    <data_reader profile_name="mwd/attitude.exclusive.recorder.reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos><max_instances>1000</max_instances><max_samples_per_instance>1000</max_samples_per_instance><max_samples>1000000</max_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>50000000</nanosec></lease_duration>
        </liveliness>
        <deadline><period><sec>0</sec><nanosec>500000000</nanosec></period></deadline>
      </qos>
    </data_reader>
    <data_writer profile_name="mwd/survey_station.exclusive.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos>
        <resourceLimitsQos><max_instances>1000</max_instances><max_samples_per_instance>100</max_samples_per_instance><max_samples>100000</max_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>50000000</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>10000000</nanosec></announcement_period>
        </liveliness>
        <deadline><period><sec>0</sec><nanosec>500000000</nanosec></period></deadline>
      </qos>
    </data_writer>
    <data_reader profile_name="mwd/survey_station.exclusive.reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos><max_instances>1000</max_instances><max_samples_per_instance>1000</max_samples_per_instance><max_samples>1000000</max_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>50000000</nanosec></lease_duration>
        </liveliness>
        <deadline><period><sec>0</sec><nanosec>500000000</nanosec></period></deadline>
      </qos>
    </data_reader>
    <data_reader profile_name="mwd/survey_station.exclusive.recorder.reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos><max_instances>1000</max_instances><max_samples_per_instance>1000</max_samples_per_instance><max_samples>1000000</max_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>50000000</nanosec></lease_duration>
        </liveliness>
        <deadline><period><sec>0</sec><nanosec>500000000</nanosec></period></deadline>
      </qos>
    </data_reader>
  </profiles>
</dds>
