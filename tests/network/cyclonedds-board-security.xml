<?xml version="1.0" encoding="UTF-8" ?>
<!-- SPDX-License-Identifier: Apache-2.0 -->
<!-- The secure board profile of the network test bed (tests/network/, case secure_link): not a
     file of its own but this fragment added after the unicast board XML, so that the board
     settings stay in one place:
       CYCLONEDDS_URI=file://config/cyclonedds-board-unicast.xml,file://tests/network/cyclonedds-board-security.xml
     (Cyclone DDS 0.10.2 reads the sources in order and merges the Domain elements.) The
     <Security> element is the one of config/security/cyclonedds-secure-loopback.xml: the three
     standard plugins (authentication, access control, cryptography), the files from the
     environment:
       ACS_SECURITY_DIR  the PKI folder (config/security/make-pki.sh DIR)
       ACS_IDENTITY      the participant's identity in it: controller, actuator or operator
     acs_task, acs_sim and acs_ctl started with --security DIR set the same settings as
     participant QoS properties of their own (one identity per participant, which takes
     precedence); with this fragment a program without --security (a Cyclone tool, acs_ctl
     without it) joins the secure bus as ACS_IDENTITY. The unicast board parameters
     (ACS_DDS_INTERFACE, ACS_DDS_SELF, ACS_DDS_PEER, ...) are as for the plain file. -->
<CycloneDDS>
  <Domain Id="any">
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
