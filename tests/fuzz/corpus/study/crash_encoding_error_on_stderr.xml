<?xml version="1.0" encoding="ISO-2022-JP"?>
<btwsim a="¬e 4"/>
