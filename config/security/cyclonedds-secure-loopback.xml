<?xml version="1.0" encoding="UTF-8" ?>
<!-- SPDX-License-Identifier: Apache-2.0 -->
<!-- The secure loopback: config/cyclonedds-loopback.xml (127.0.0.1, no multicast, unicast
     discovery) plus DDS Security with the three standard plugins of Cyclone DDS 0.10.2
     (authentication, access control, cryptography; the bare library names load without
     paths). The files come from the environment:
       ACS_SECURITY_DIR  the PKI folder (config/security/make-pki.sh BUILD/security)
       ACS_IDENTITY      the participant's identity in it: controller, actuator or operator
     acs_task and acs_sim started with --security DIR set the same settings as participant
     QoS properties of their own (one identity per participant); this file is what a
     Cyclone tool or another program joins the secure bus with, e.g.
       ACS_SECURITY_DIR=build/security ACS_IDENTITY=operator \
       CYCLONEDDS_URI=file://$PWD/config/security/cyclonedds-secure-loopback.xml  program -->
<CycloneDDS>
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>40</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <Security>
      <Authentication>
        <Library path="dds_security_auth" initFunction="init_authentication" finalizeFunction="finalize_authentication"/>
        <IdentityCA>file:${ACS_SECURITY_DIR}/identity_ca.pem</IdentityCA>
        <IdentityCertificate>file:${ACS_SECURITY_DIR}/${ACS_IDENTITY}/cert.pem</IdentityCertificate>
        <PrivateKey>file:${ACS_SECURITY_DIR}/${ACS_IDENTITY}/key.pem</PrivateKey>
      </Authentication>
      <AccessControl>
        <Library path="dds_security_ac" initFunction="init_access_control" finalizeFunction="finalize_access_control"/>
        <PermissionsCA>file:${ACS_SECURITY_DIR}/permissions_ca.pem</PermissionsCA>
        <Governance>file:${ACS_SECURITY_DIR}/governance.p7s</Governance>
        <Permissions>file:${ACS_SECURITY_DIR}/${ACS_IDENTITY}/permissions.p7s</Permissions>
      </AccessControl>
      <Cryptographic>
        <Library path="dds_security_crypto" initFunction="init_crypto" finalizeFunction="finalize_crypto"/>
      </Cryptographic>
    </Security>
  </Domain>
</CycloneDDS>
